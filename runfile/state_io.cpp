// runfile/state_io.cpp: levels, points and run states in HDF5.
#include "runfile/state_io.h"

#include <hdf5.h>

#include <stdexcept>
#include <string>

#include "runfile/h5.h"
#include "runfile/layout.h"
#include "runfile/records.h"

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

// The length of `values`, checked against the `expected` total of a count column.
template <class T>
void expect_total(hid_t group, const std::string& name, const std::vector<T>& values, size_t expected) {
  if (values.size() != expected)
    damaged(group, name + " has " + std::to_string(values.size()) + " values, expected " +
                       std::to_string(expected));
}

}  // namespace

void write_level(hid_t group, const sbb::Level& level) {
  const h5::Storage st = once();
  const Shape shape;
  {
    h5::Handle g = h5::create_group(group, "symbionts");
    write_table(g.id(), symbiont_columns(), shape, level.symbionts, st);
    std::vector<uint8_t> code;
    for (const sbb::Symbiont& s : level.symbionts)
      for (const sbb::Instruction& in : s.program.code)
        code.insert(code.end(), {in.op, in.from_state, in.dst, in.src});
    h5::create(g.id(), "code", code, 4, st);
  }
  {
    h5::Handle g = h5::create_group(group, "hosts");
    write_table(g.id(), host_columns(), shape, level.hosts, st);
    std::vector<int64_t> members;
    std::vector<sbb::PointOutcome> outcomes;
    for (const sbb::Host& h : level.hosts) {
      members.insert(members.end(), h.members.begin(), h.members.end());
      outcomes.insert(outcomes.end(), h.outcomes.begin(), h.outcomes.end());
    }
    h5::create(g.id(), "members", members, 0, st);
    write_table(g.id(), host_outcome_columns(), shape, outcomes, st);
  }
  h5::set_attr(group, "symbionts", static_cast<int64_t>(level.symbionts.size()));
  h5::set_attr(group, "hosts", static_cast<int64_t>(level.hosts.size()));
}

sbb::Level read_level(hid_t group, const sbb::ProgramShape& shape) {
  sbb::Level level;
  {
    h5::Handle g = h5::open_group(group, "symbionts");
    level.symbionts = read_table(g.id(), symbiont_columns());  // code sized by code_length
    int64_t instructions = 0;
    for (const sbb::Symbiont& s : level.symbionts) instructions += static_cast<int64_t>(s.program.code.size());
    const std::vector<uint8_t> code = h5::read_all<uint8_t>(g.id(), "code");
    expect_total(g.id(), "code", code, static_cast<size_t>(instructions) * 4);
    size_t at = 0;
    for (sbb::Symbiont& s : level.symbionts) {
      for (sbb::Instruction& in : s.program.code) {
        in = {code[at], code[at + 1], code[at + 2], code[at + 3]};
        at += 4;
      }
      sbb::compile(s.program, shape);
    }
  }
  {
    h5::Handle g = h5::open_group(group, "hosts");
    level.hosts = read_table(g.id(), host_columns());  // members and outcomes sized by their counts
    size_t nm = 0, no = 0;
    for (const sbb::Host& h : level.hosts) {
      nm += h.members.size();
      no += h.outcomes.size();
    }
    const std::vector<int64_t> members = h5::read_all<int64_t>(g.id(), "members");
    expect_total(g.id(), "members", members, nm);
    const std::vector<sbb::PointOutcome> outcomes = read_table(g.id(), host_outcome_columns());
    expect_total(g.id(), "outcome_point_id", outcomes, no);
    size_t m = 0, k = 0;
    for (sbb::Host& h : level.hosts) {
      for (int64_t& id : h.members) id = members[m++];
      for (sbb::PointOutcome& o : h.outcomes) o = outcomes[k++];
      // Every member must be a symbiont of this level (the policy graph
      // relies on it).
      for (int64_t sid : h.members)
        if (sbb::find_symbiont(level, sid) < 0)
          damaged(g.id(), "host " + std::to_string(h.id) + " names symbiont " + std::to_string(sid) +
                              ", which the level does not hold");
    }
  }
  return level;
}

void write_points(hid_t group, const std::vector<sbb::Point>& points) {
  write_table(group, point_columns(), Shape{}, points, once());
}

std::vector<sbb::Point> read_points(hid_t group) {
  const h5::Dims d = h5::dims(group, "v");
  if (d.cols != static_cast<hsize_t>(sbb::kMaxPointDim))
    damaged(group, "v has " + std::to_string(d.cols) + " values a point, expected " +
                       std::to_string(sbb::kMaxPointDim));
  return read_table(group, point_columns());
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
  write_attributes(group, state_attributes(), s);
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
  read_attributes(group, state_attributes(), s);
  return s;
}

std::vector<const sbb::Level*> policy_levels(const sbb::RunState& state) {
  std::vector<const sbb::Level*> out;
  for (const sbb::Level& l : state.frozen) out.push_back(&l);
  if (!state.current.hosts.empty()) out.push_back(&state.current);
  return out;
}

void write_task(hid_t file, const sbb::Task& task, int registers) {
  h5::Handle g = h5::create_group(file, "task");
  TaskShape shape;
  shape.state_dim = task.state_dim();
  shape.raw_dim = static_cast<int>(task.raw_state_names().size());
  shape.point_dim = static_cast<int>(task.point_names().size());
  shape.num_actions = task.num_actions();
  shape.registers = registers;
  shape.evaluation_mode = task.evaluation_mode();
  write_attributes(g.id(), task_attributes(), shape);
  h5::write_strings(g.id(), "state_names", task.state_names());
  h5::write_strings(g.id(), "raw_state_names", task.raw_state_names());
  h5::write_strings(g.id(), "action_names", task.action_names());
  h5::write_strings(g.id(), "point_names", task.point_names());
  h5::write_strings(g.id(), "point_routines", task.point_routines());
  h5::write_strings(g.id(), "reward_modes", task.reward_modes());
  h5::write_strings(g.id(), "end_reasons", task.end_reasons());
}

}  // namespace runfile
