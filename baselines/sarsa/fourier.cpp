// baselines/sarsa/fourier.cpp: the Fourier basis (see fourier.h).
#include "baselines/sarsa/fourier.h"
#include "base/dmath.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace baselines::sarsa {

FourierBasis::FourierBasis(int dims, int order) : dims_(dims), order_(order), size_(1) {
  if (dims < 1 || order < 0 || order > 255)
    throw std::invalid_argument("fourier basis: need dims >= 1 and 0 <= order <= 255");
  for (int j = 0; j < dims; ++j) {
    if (static_cast<int64_t>(size_) * (order + 1) > 1000000)
      throw std::invalid_argument("fourier basis: (order + 1)^dims exceeds 1,000,000 functions");
    size_ *= order + 1;
  }
  coefficients_.resize(static_cast<size_t>(size_) * static_cast<size_t>(dims));
  norms_.resize(static_cast<size_t>(size_));
  for (int i = 0; i < size_; ++i) {
    int rest = i;
    double sq = 0.0;
    for (int j = 0; j < dims; ++j) {
      int c = rest % (order + 1);
      rest /= order + 1;
      coefficients_[static_cast<size_t>(i * dims + j)] = static_cast<uint8_t>(c);
      sq += static_cast<double>(c) * c;
    }
    norms_[static_cast<size_t>(i)] = std::sqrt(sq);
  }
}

FourierBasis::Workspace FourierBasis::workspace() const {
  Workspace ws;
  const size_t n1 = static_cast<size_t>(order_ + 1);
  ws.harm_cos.resize(static_cast<size_t>(dims_) * n1);
  ws.harm_sin.resize(static_cast<size_t>(dims_) * n1);
  const size_t partial = static_cast<size_t>(size_) / n1;  // largest partial product
  for (auto* v : {&ws.cos_a, &ws.sin_a, &ws.cos_b, &ws.sin_b}) v->resize(partial);
  return ws;
}

void FourierBasis::features(std::span<const double> s, std::span<double> phi,
                            Workspace& ws) const {
  const int n1 = order_ + 1;
  // Harmonics per dimension: cos/sin(pi k s_j), k = 0..n, from one cos and
  // one sin by angle addition.
  for (int j = 0; j < dims_; ++j) {
    double* hc = &ws.harm_cos[static_cast<size_t>(j * n1)];
    double* hs = &ws.harm_sin[static_cast<size_t>(j * n1)];
    const double a = std::numbers::pi * s[static_cast<size_t>(j)];
    const double c1 = dmath::cos(a), s1 = dmath::sin(a);
    hc[0] = 1.0;
    hs[0] = 0.0;
    for (int k = 1; k < n1; ++k) {
      hc[k] = hc[k - 1] * c1 - hs[k - 1] * s1;
      hs[k] = hs[k - 1] * c1 + hc[k - 1] * s1;
    }
  }
  if (dims_ == 1) {
    for (int k = 0; k < n1; ++k) phi[static_cast<size_t>(k)] = ws.harm_cos[static_cast<size_t>(k)];
    return;
  }
  // Partial sums over dimensions 0..m-1, index i = sum c_j (n+1)^j: start
  // with dimension 0, add one dimension at a time; the last one writes only
  // the cosines, straight into phi.
  double* ca = ws.cos_a.data();
  double* sa = ws.sin_a.data();
  double* cb = ws.cos_b.data();
  double* sb = ws.sin_b.data();
  for (int k = 0; k < n1; ++k) {
    ca[k] = ws.harm_cos[static_cast<size_t>(k)];
    sa[k] = ws.harm_sin[static_cast<size_t>(k)];
  }
  int count = n1;  // entries in (ca, sa)
  for (int j = 1; j < dims_; ++j) {
    const double* hc = &ws.harm_cos[static_cast<size_t>(j * n1)];
    const double* hs = &ws.harm_sin[static_cast<size_t>(j * n1)];
    const bool last = j == dims_ - 1;
    for (int k = 0; k < n1; ++k) {
      const size_t base = static_cast<size_t>(k) * static_cast<size_t>(count);
      if (last) {
        for (int p = 0; p < count; ++p)
          phi[base + static_cast<size_t>(p)] = ca[p] * hc[k] - sa[p] * hs[k];
      } else {
        for (int p = 0; p < count; ++p) {
          cb[base + static_cast<size_t>(p)] = ca[p] * hc[k] - sa[p] * hs[k];
          sb[base + static_cast<size_t>(p)] = sa[p] * hc[k] + ca[p] * hs[k];
        }
      }
    }
    count *= n1;
    std::swap(ca, cb);
    std::swap(sa, sb);
  }
}

double FourierBasis::feature_direct(int i, std::span<const double> s) const {
  double dot = 0.0;
  for (int j = 0; j < dims_; ++j) dot += coefficient(i, j) * s[static_cast<size_t>(j)];
  return dmath::cos(std::numbers::pi * dot);
}

}  // namespace baselines::sarsa
