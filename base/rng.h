// base/rng.h: the project's one random generator type, Rng (PCG32), and the
// few draws the project needs. Every random stream in a run is an Rng seeded
// from the run's seed; nothing uses std::random_device or the
// std::*_distribution templates, whose output differs between standard
// libraries. The same seed gives the same numbers on every platform.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace sbb {

// PCG32 (O'Neill 2014, "PCG: A family of simple fast space-efficient
// statistically good algorithms"): 64-bit LCG state, 32-bit output by the
// XSH-RR permutation. `stream` selects one of 2^63 independent sequences.
class Rng {
 public:
  static constexpr uint64_t kDefaultState = 0x853c49e6748fea9bULL;
  static constexpr uint64_t kDefaultStream = 0xda3e39cb94b95bdbULL;
  static constexpr uint64_t kMultiplier = 0x5851f42d4c957f2dULL;

  Rng() : state_(kDefaultState), inc_(kDefaultStream) {}
  Rng(uint64_t seed, uint64_t stream) { seed_with(seed, stream); }

  // Restarts the generator at (seed, stream), as pcg32_srandom_r does.
  void seed_with(uint64_t seed, uint64_t stream) {
    state_ = 0u;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }

  // Uniform on [0, 2^32).
  uint32_t next_u32() {
    uint64_t old = state_;
    state_ = old * kMultiplier + inc_;
    auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  // Uniform on [0, 2^64): two draws.
  uint64_t next_u64() {
    uint64_t hi = next_u32();
    return (hi << 32) | next_u32();
  }

  // Uniform integer on [0, n), n >= 1, without modulo bias (rejection).
  uint32_t below(uint32_t n) {
    uint32_t threshold = (~n + 1u) % n;  // 2^32 mod n
    for (;;) {
      uint32_t r = next_u32();
      if (r >= threshold) return r % n;
    }
  }

  // Uniform integer on [lo, hi], lo <= hi.
  int32_t between(int32_t lo, int32_t hi) {
    return lo + static_cast<int32_t>(below(static_cast<uint32_t>(hi - lo) + 1u));
  }

  // Uniform double on [0, 1) with 53 random bits.
  double uniform() {
    return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
  }

  // Uniform double on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // True with probability p (p <= 0: never, p >= 1: always).
  bool chance(double p) { return uniform() < p; }

  // The full generator state, for checkpoints. Restoring both words resumes
  // the exact sequence.
  uint64_t state() const { return state_; }
  uint64_t increment() const { return inc_; }
  void restore(uint64_t state, uint64_t increment) {
    state_ = state;
    inc_ = increment;
  }

  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  uint64_t state_;
  uint64_t inc_;
};

// Derives a well-mixed 64-bit seed from a run seed and a purpose tag
// (SplitMix64 finaliser), so that streams of one run are independent.
inline uint64_t derive_seed(uint64_t seed, uint64_t tag) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (tag + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace sbb
