// baselines/sarsa/tiles.h: tile coding with hashing, in the semantics of
// Sutton's tile-coding software (tiles3, "tiles(size, numtilings, floats)"
// with an integer memory size), written from that semantics:
//
//   - the caller's floats f_j are in units of tile widths (here: (s_j - lo_j)
//     / (hi_j - lo_j) * tiles_j, so a tiling has tiles_j tiles across the
//     range of dimension j, plus one for the displacement);
//   - q_j = floor(f_j * T) for T tilings;
//   - tiling t (0..T-1) displaces dimension j by t (2 j + 1) / T tiles (the
//     "asymmetric" displacement 1, 3, 5, ... of tiles3): its coordinates are
//     (t, floor((q_0 + t) / T), floor((q_1 + 3 t) / T), ...);
//   - each coordinate tuple is hashed into [0, memory).
//
// The hash is ours (tiles3's integer-size mode uses Python's tuple hash,
// which is neither specified nor portable): a SplitMix64 fold of the
// coordinates, so tile indices are the same on every platform. tiles3's
// index-hash-table mode (first-come indices) is not used: it is stateful,
// and the stateless mode makes the learned policy a pure function of the
// weights.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace baselines::sarsa {

struct TileCodingSpec {
  int tilings = 16;              // T, >= 1 (tiles3 advises a power of 2 >= 4 d)
  std::vector<int> tiles;        // tiles across the range of each dimension, >= 1
  std::vector<double> lo, hi;    // the range of each dimension, lo < hi
  int memory = 65536;            // hashed indices per action, >= 1
};

class TileCoder {
 public:
  // Throws std::invalid_argument on a spec out of range.
  explicit TileCoder(TileCodingSpec spec);

  int dims() const { return static_cast<int>(spec_.tiles.size()); }
  int tilings() const { return spec_.tilings; }
  int memory() const { return spec_.memory; }
  const TileCodingSpec& spec() const { return spec_; }

  // The coordinates of tiling t for state s: out[0] = t, out[1 + j] =
  // floor((q_j + t (2 j + 1)) / T) with q_j = floor(f_j T) (see above).
  // `out` has dims() + 1 values.
  void coordinates(std::span<const double> s, int t, std::span<int64_t> out) const;

  // The active tile of every tiling, hashed into [0, memory): `out` has
  // tilings() values. Allocation-free.
  void indices(std::span<const double> s, std::span<int32_t> out) const;

  // The hash of one coordinate tuple into [0, memory).
  int32_t hash(std::span<const int64_t> coords) const;

 private:
  TileCodingSpec spec_;
  std::vector<double> scale_;  // tiles_j / (hi_j - lo_j)
};

}  // namespace baselines::sarsa
