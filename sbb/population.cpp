// sbb/population.cpp: look-ups in a level, and the state fingerprint.
#include "sbb/population.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace sbb {

int find_symbiont(const Level& level, int64_t id) {
  auto it = std::lower_bound(level.symbionts.begin(), level.symbionts.end(), id,
                             [](const Symbiont& s, int64_t v) { return s.id < v; });
  if (it == level.symbionts.end() || it->id != id) return -1;
  return static_cast<int>(it - level.symbionts.begin());
}

int find_host(const Level& level, int64_t id) {
  auto it = std::lower_bound(level.hosts.begin(), level.hosts.end(), id,
                             [](const Host& h, int64_t v) { return h.id < v; });
  if (it == level.hosts.end() || it->id != id) return -1;
  return static_cast<int>(it - level.hosts.begin());
}

namespace {

// FNV-1a over 64-bit words.
struct Digest {
  uint64_t h = 0xcbf29ce484222325ULL;
  void word(uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xffu;
      h *= 0x100000001b3ULL;
    }
  }
  void real(double d) { word(std::bit_cast<uint64_t>(d)); }
  void outcome(const Outcome& o) {
    real(o.G);
    word(o.solved);
    word(static_cast<uint64_t>(o.steps));
    real(o.raw_return);
    word(static_cast<uint64_t>(o.reason));
  }
  void level(const Level& l) {
    word(l.symbionts.size());
    for (const Symbiont& s : l.symbionts) {
      word(static_cast<uint64_t>(s.id));
      word(static_cast<uint64_t>(s.action));
      word(static_cast<uint64_t>(s.created));
      word(s.program.code.size());
      for (const Instruction& in : s.program.code)
        word(uint64_t{in.op} | uint64_t{in.from_state} << 8 | uint64_t{in.dst} << 16 |
             uint64_t{in.src} << 24);
    }
    word(l.hosts.size());
    for (const Host& h : l.hosts) {
      word(static_cast<uint64_t>(h.id));
      word(static_cast<uint64_t>(h.created));
      for (int64_t m : h.members) word(static_cast<uint64_t>(m));
      word(static_cast<uint64_t>(h.context.episodes));
      real(h.context.sum_return);
      word(h.outcomes.size());
      for (const PointOutcome& o : h.outcomes) {
        word(static_cast<uint64_t>(o.point_id));
        outcome(o.outcome);
      }
    }
  }
};

}  // namespace

uint64_t fingerprint(const RunState& s) {
  Digest d;
  d.word(s.frozen.size());
  for (const Level& l : s.frozen) d.level(l);
  d.level(s.current);
  d.word(s.points.size());
  for (const Point& p : s.points) {
    d.word(static_cast<uint64_t>(p.id));
    for (double v : p.v) d.real(v);
  }
  d.word(static_cast<uint64_t>(s.next_symbiont_id));
  d.word(static_cast<uint64_t>(s.next_host_id));
  d.word(static_cast<uint64_t>(s.next_point_id));
  d.word(static_cast<uint64_t>(s.phase));
  d.word(static_cast<uint64_t>(s.phase_generation));
  d.word(static_cast<uint64_t>(s.generation));
  d.word(s.phase_started);
  d.word(s.point_rng.state());
  d.word(s.point_rng.increment());
  d.word(s.variation_rng.state());
  d.word(s.variation_rng.increment());
  return d.h;
}

}  // namespace sbb
