// experiments/runfile/state_io.cpp: levels, points and run states in HDF5.
#include "experiments/runfile/state_io.h"

#include <numeric>
#include <stdexcept>
#include <string>

#include "experiments/runfile/h5.h"
#include "experiments/runfile/layout.h"

namespace runfile {

namespace {

std::string name_of(hid_t obj) {
  char buf[512];
  ssize_t n = H5Iget_name(obj, buf, sizeof buf);
  return n > 0 ? std::string(buf) : std::string("<group>");
}

[[noreturn]] void damaged(hid_t group, const std::string& what) {
  throw std::runtime_error(name_of(group) + ": " + what + " (the file is damaged or was not "
                           "written by this program)");
}

template <class T>
std::vector<T> read_n(hid_t group, const std::string& name, size_t expected) {
  std::vector<T> v = h5::read_all<T>(group, name);
  if (v.size() != expected)
    damaged(group, name + " has " + std::to_string(v.size()) + " values, expected " +
                       std::to_string(expected));
  return v;
}

int64_t total(const std::vector<int32_t>& counts) {
  int64_t t = 0;
  for (int32_t c : counts) {
    if (c < 0) return -1;
    t += c;
  }
  return t;
}

}  // namespace

void write_level(hid_t group, const sbb::Level& level) {
  const h5::Storage st = once();
  {
    h5::Handle g = h5::create_group(group, "symbionts");
    std::vector<int64_t> id, created;
    std::vector<int32_t> action, length;
    std::vector<uint8_t> code;
    for (const sbb::Symbiont& s : level.symbionts) {
      id.push_back(s.id);
      action.push_back(s.action);
      created.push_back(s.created);
      length.push_back(static_cast<int32_t>(s.program.code.size()));
      for (const sbb::Instruction& in : s.program.code) {
        code.insert(code.end(), {in.op, in.from_state, in.dst, in.src});
      }
    }
    h5::create(g.id(), "id", id, 0, st);
    h5::create(g.id(), "action", action, 0, st);
    h5::create(g.id(), "created", created, 0, st);
    h5::create(g.id(), "code_length", length, 0, st);
    h5::create(g.id(), "code", code, 4, st);
  }
  {
    h5::Handle g = h5::create_group(group, "hosts");
    std::vector<int64_t> id, created, members, ctx_episodes, o_point;
    std::vector<int32_t> member_count, outcome_count, o_steps, o_reason;
    std::vector<double> ctx_sum, o_G, o_raw;
    std::vector<uint8_t> o_solved;
    for (const sbb::Host& h : level.hosts) {
      id.push_back(h.id);
      created.push_back(h.created);
      member_count.push_back(static_cast<int32_t>(h.members.size()));
      members.insert(members.end(), h.members.begin(), h.members.end());
      ctx_episodes.push_back(h.context.episodes);
      ctx_sum.push_back(h.context.sum_return);
      outcome_count.push_back(static_cast<int32_t>(h.outcomes.size()));
      for (const sbb::PointOutcome& o : h.outcomes) {
        o_point.push_back(o.point_id);
        o_G.push_back(o.outcome.G);
        o_solved.push_back(o.outcome.solved ? 1 : 0);
        o_steps.push_back(o.outcome.steps);
        o_raw.push_back(o.outcome.raw_return);
        o_reason.push_back(o.outcome.reason);
      }
    }
    h5::create(g.id(), "id", id, 0, st);
    h5::create(g.id(), "created", created, 0, st);
    h5::create(g.id(), "member_count", member_count, 0, st);
    h5::create(g.id(), "members", members, 0, st);
    h5::create(g.id(), "context_episodes", ctx_episodes, 0, st);
    h5::create(g.id(), "context_sum_return", ctx_sum, 0, st);
    h5::create(g.id(), "outcome_count", outcome_count, 0, st);
    h5::create(g.id(), "outcome_point_id", o_point, 0, st);
    h5::create(g.id(), "outcome_G", o_G, 0, st);
    h5::create_bools(g.id(), "outcome_solved", o_solved, st);
    h5::create(g.id(), "outcome_steps", o_steps, 0, st);
    h5::create(g.id(), "outcome_raw_return", o_raw, 0, st);
    h5::create(g.id(), "outcome_reason", o_reason, 0, st);
  }
  h5::set_attr(group, "symbionts", static_cast<int64_t>(level.symbionts.size()));
  h5::set_attr(group, "hosts", static_cast<int64_t>(level.hosts.size()));
}

sbb::Level read_level(hid_t group, const sbb::ProgramShape& shape) {
  sbb::Level level;
  {
    h5::Handle g = h5::open_group(group, "symbionts");
    std::vector<int64_t> id = h5::read_all<int64_t>(g.id(), "id");
    const size_t n = id.size();
    std::vector<int32_t> action = read_n<int32_t>(g.id(), "action", n);
    std::vector<int64_t> created = read_n<int64_t>(g.id(), "created", n);
    std::vector<int32_t> length = read_n<int32_t>(g.id(), "code_length", n);
    const int64_t instructions = total(length);
    if (instructions < 0) damaged(g.id(), "negative code_length");
    std::vector<uint8_t> code = read_n<uint8_t>(g.id(), "code", static_cast<size_t>(instructions) * 4);
    size_t at = 0;
    for (size_t i = 0; i < n; ++i) {
      sbb::Symbiont s;
      s.id = id[i];
      s.action = action[i];
      s.created = created[i];
      for (int32_t k = 0; k < length[i]; ++k, at += 4)
        s.program.code.push_back({code[at], code[at + 1], code[at + 2], code[at + 3]});
      sbb::compile(s.program, shape);
      level.symbionts.push_back(std::move(s));
    }
  }
  {
    h5::Handle g = h5::open_group(group, "hosts");
    std::vector<int64_t> id = h5::read_all<int64_t>(g.id(), "id");
    const size_t n = id.size();
    std::vector<int64_t> created = read_n<int64_t>(g.id(), "created", n);
    std::vector<int32_t> member_count = read_n<int32_t>(g.id(), "member_count", n);
    std::vector<int32_t> outcome_count = read_n<int32_t>(g.id(), "outcome_count", n);
    const int64_t nm = total(member_count), no = total(outcome_count);
    if (nm < 0 || no < 0) damaged(g.id(), "negative member or outcome count");
    std::vector<int64_t> members = read_n<int64_t>(g.id(), "members", static_cast<size_t>(nm));
    std::vector<int64_t> ctx_episodes = read_n<int64_t>(g.id(), "context_episodes", n);
    std::vector<double> ctx_sum = read_n<double>(g.id(), "context_sum_return", n);
    const auto o = static_cast<size_t>(no);
    std::vector<int64_t> o_point = read_n<int64_t>(g.id(), "outcome_point_id", o);
    std::vector<double> o_G = read_n<double>(g.id(), "outcome_G", o);
    std::vector<uint8_t> o_solved = h5::read_bools(g.id(), "outcome_solved", 0, o);
    std::vector<int32_t> o_steps = read_n<int32_t>(g.id(), "outcome_steps", o);
    std::vector<double> o_raw = read_n<double>(g.id(), "outcome_raw_return", o);
    std::vector<int32_t> o_reason = read_n<int32_t>(g.id(), "outcome_reason", o);
    size_t m = 0, k = 0;
    for (size_t i = 0; i < n; ++i) {
      sbb::Host h;
      h.id = id[i];
      h.created = created[i];
      h.members.assign(members.begin() + static_cast<std::ptrdiff_t>(m),
                       members.begin() + static_cast<std::ptrdiff_t>(m + member_count[i]));
      m += static_cast<size_t>(member_count[i]);
      h.context.episodes = ctx_episodes[i];
      h.context.sum_return = ctx_sum[i];
      for (int32_t j = 0; j < outcome_count[i]; ++j, ++k) {
        sbb::PointOutcome po;
        po.point_id = o_point[k];
        po.outcome.G = o_G[k];
        po.outcome.solved = o_solved[k] != 0;
        po.outcome.steps = o_steps[k];
        po.outcome.raw_return = o_raw[k];
        po.outcome.reason = o_reason[k];
        h.outcomes.push_back(po);
      }
      // Every member must be a symbiont of this level (the policy graph
      // relies on it).
      for (int64_t sid : h.members)
        if (sbb::find_symbiont(level, sid) < 0)
          damaged(g.id(), "host " + std::to_string(h.id) + " names symbiont " + std::to_string(sid) +
                              ", which the level does not hold");
      level.hosts.push_back(std::move(h));
    }
  }
  return level;
}

void write_points(hid_t group, const std::vector<sbb::Point>& points) {
  std::vector<int64_t> id;
  std::vector<double> v;
  for (const sbb::Point& p : points) {
    id.push_back(p.id);
    v.insert(v.end(), p.v.begin(), p.v.end());
  }
  h5::create(group, "id", id, 0, once());
  h5::create(group, "v", v, sbb::kMaxPointDim, once());
}

std::vector<sbb::Point> read_points(hid_t group) {
  std::vector<int64_t> id = h5::read_all<int64_t>(group, "id");
  h5::Dims d = h5::dims(group, "v");
  if (d.rows != id.size() || d.cols != static_cast<hsize_t>(sbb::kMaxPointDim))
    damaged(group, "v is " + std::to_string(d.rows) + " x " + std::to_string(d.cols) + ", expected " +
                       std::to_string(id.size()) + " x " + std::to_string(sbb::kMaxPointDim));
  std::vector<double> v = h5::read_all<double>(group, "v");
  std::vector<sbb::Point> out(id.size());
  for (size_t i = 0; i < id.size(); ++i) {
    out[i].id = id[i];
    for (int k = 0; k < sbb::kMaxPointDim; ++k) out[i].v[static_cast<size_t>(k)] = v[i * sbb::kMaxPointDim + static_cast<size_t>(k)];
  }
  return out;
}

void write_state(hid_t group, const sbb::RunState& s) {
  {
    h5::Handle frozen = h5::create_group(group, "frozen");
    for (size_t l = 0; l < s.frozen.size(); ++l) {
      h5::Handle g = h5::create_group(frozen.id(), "level_" + std::to_string(l));
      write_level(g.id(), s.frozen[l]);
    }
  }
  {
    h5::Handle g = h5::create_group(group, "current");
    write_level(g.id(), s.current);
  }
  {
    h5::Handle g = h5::create_group(group, "points");
    write_points(g.id(), s.points);
  }
  h5::set_attr(group, "frozen_levels", static_cast<int64_t>(s.frozen.size()));
  h5::set_attr(group, "next_symbiont_id", s.next_symbiont_id);
  h5::set_attr(group, "next_host_id", s.next_host_id);
  h5::set_attr(group, "next_point_id", s.next_point_id);
  h5::set_attr(group, "phase", static_cast<int64_t>(s.phase));
  h5::set_attr(group, "phase_generation", s.phase_generation);
  h5::set_attr(group, "generation", s.generation);
  h5::set_bool_attr(group, "phase_started", s.phase_started);
  h5::set_attr(group, "point_rng_state", s.point_rng.state());
  h5::set_attr(group, "point_rng_increment", s.point_rng.increment());
  h5::set_attr(group, "variation_rng_state", s.variation_rng.state());
  h5::set_attr(group, "variation_rng_increment", s.variation_rng.increment());
}

sbb::RunState read_state(hid_t group, const sbb::ProgramShape& shape) {
  sbb::RunState s;
  const int64_t frozen_levels = h5::attr_int(group, "frozen_levels");
  if (frozen_levels < 0 || frozen_levels >= sbb::kMaxLevels)
    damaged(group, "frozen_levels = " + std::to_string(frozen_levels));
  {
    h5::Handle frozen = h5::open_group(group, "frozen");
    for (int64_t l = 0; l < frozen_levels; ++l) {
      h5::Handle g = h5::open_group(frozen.id(), "level_" + std::to_string(l));
      s.frozen.push_back(read_level(g.id(), shape));
    }
  }
  {
    h5::Handle g = h5::open_group(group, "current");
    s.current = read_level(g.id(), shape);
  }
  {
    h5::Handle g = h5::open_group(group, "points");
    s.points = read_points(g.id());
  }
  s.next_symbiont_id = h5::attr_int(group, "next_symbiont_id");
  s.next_host_id = h5::attr_int(group, "next_host_id");
  s.next_point_id = h5::attr_int(group, "next_point_id");
  s.phase = static_cast<int32_t>(h5::attr_int(group, "phase"));
  s.phase_generation = h5::attr_int(group, "phase_generation");
  s.generation = h5::attr_int(group, "generation");
  s.phase_started = h5::attr_bool(group, "phase_started");
  s.point_rng.restore(h5::attr_uint(group, "point_rng_state"),
                      h5::attr_uint(group, "point_rng_increment"));
  s.variation_rng.restore(h5::attr_uint(group, "variation_rng_state"),
                          h5::attr_uint(group, "variation_rng_increment"));
  return s;
}

std::vector<const sbb::Level*> policy_levels(const sbb::RunState& state) {
  std::vector<const sbb::Level*> out;
  for (const sbb::Level& l : state.frozen) out.push_back(&l);
  if (!state.current.hosts.empty()) out.push_back(&state.current);
  return out;
}

}  // namespace runfile
