// baselines/sarsa/tiles.cpp: hashed tile coding (see tiles.h).
#include "baselines/sarsa/tiles.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace baselines::sarsa {

namespace {

// Largest number of dimensions (the coordinate tuple lives on the stack).
constexpr int kMaxDims = 16;

// Floor division for a possibly negative numerator (Python's //).
int64_t floor_div(int64_t a, int64_t b) {
  int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

TileCoder::TileCoder(TileCodingSpec spec) : spec_(std::move(spec)) {
  const size_t d = spec_.tiles.size();
  if (d < 1 || d > static_cast<size_t>(kMaxDims))
    throw std::invalid_argument("tile coding: need 1 to 16 dimensions");
  if (spec_.lo.size() != d || spec_.hi.size() != d)
    throw std::invalid_argument("tile coding: tiles, lo and hi need one value per dimension");
  if (spec_.tilings < 1 || spec_.memory < 1)
    throw std::invalid_argument("tile coding: tilings and memory must be >= 1");
  for (size_t j = 0; j < d; ++j) {
    if (spec_.tiles[j] < 1) throw std::invalid_argument("tile coding: tiles must be >= 1");
    if (!(spec_.lo[j] < spec_.hi[j])) throw std::invalid_argument("tile coding: need lo < hi");
    scale_.push_back(spec_.tiles[j] / (spec_.hi[j] - spec_.lo[j]));
  }
}

void TileCoder::coordinates(std::span<const double> s, int t, std::span<int64_t> out) const {
  const int64_t T = spec_.tilings;
  out[0] = t;
  int64_t b = t;  // displacement of dimension j: t (2 j + 1)
  for (int j = 0; j < dims(); ++j) {
    const double f = (s[static_cast<size_t>(j)] - spec_.lo[static_cast<size_t>(j)]) *
                     scale_[static_cast<size_t>(j)];
    const auto q = static_cast<int64_t>(std::floor(f * static_cast<double>(T)));
    out[static_cast<size_t>(j) + 1] = floor_div(q + b, T);
    b += 2 * static_cast<int64_t>(t);
  }
}

int32_t TileCoder::hash(std::span<const int64_t> coords) const {
  uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (int64_t c : coords) h = mix(h ^ static_cast<uint64_t>(c)) + 0x9e3779b97f4a7c15ULL;
  return static_cast<int32_t>(h % static_cast<uint64_t>(spec_.memory));
}

void TileCoder::indices(std::span<const double> s, std::span<int32_t> out) const {
  std::array<int64_t, kMaxDims + 1> coords{};
  const std::span<int64_t> c(coords.data(), static_cast<size_t>(dims()) + 1);
  for (int t = 0; t < spec_.tilings; ++t) {
    coordinates(s, t, c);
    out[static_cast<size_t>(t)] = hash(c);
  }
}

}  // namespace baselines::sarsa
