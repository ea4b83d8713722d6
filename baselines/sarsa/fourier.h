// baselines/sarsa/fourier.h: the Fourier basis of Konidaris, Osentoski and
// Thomas (AAAI 2011), full coupled form: for a state s scaled to [0, 1]^d and
// an order n, the functions
//
//   phi_i(s) = cos(pi * c_i . s),   c_i in {0, ..., n}^d,
//
// (n + 1)^d of them (625 for d = 4, n = 4), with the paper's learning rates
// alpha_i = alpha / ||c_i|| (alpha for c = 0).
//
// Index order: i = sum_j c_i[j] (n + 1)^j (dimension 0 varies fastest).
//
// Cost: features() makes 2 libm calls per dimension (cos and sin of pi s_j)
// and no others. The per-dimension harmonics cos/sin(pi k s_j), k = 2..n,
// follow by the angle-addition recurrence, and the coupled terms are built one
// dimension at a time by the same identity,
//   cos(a + b) = cos a cos b - sin a sin b,  sin(a + b) = sin a cos b + cos a sin b,
// so the 625 cosines cost 8 libm calls and about 4 (n + 1)^d multiplications
// (docs/baselines.md, "Cost").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace baselines::sarsa {

class FourierBasis {
 public:
  // d = `dims` >= 1 state variables, order n >= 0; (n + 1)^d <= 1,000,000.
  // Throws std::invalid_argument otherwise.
  FourierBasis(int dims, int order);

  int dims() const { return dims_; }
  int order() const { return order_; }
  int size() const { return size_; }  // (n + 1)^d

  // c_i[j], 0 <= i < size(), 0 <= j < dims().
  int coefficient(int i, int j) const { return coefficients_[static_cast<size_t>(i * dims_ + j)]; }
  // ||c_i|| (Euclidean).
  double norm(int i) const { return norms_[static_cast<size_t>(i)]; }
  // The paper's learning rate of function i for base rate `alpha`.
  double rate(int i, double alpha) const { return norms_[static_cast<size_t>(i)] > 0.0 ? alpha / norms_[static_cast<size_t>(i)] : alpha; }

  // Scratch space for features(), one per thread.
  struct Workspace {
    std::vector<double> harm_cos, harm_sin;  // dims x (n + 1)
    std::vector<double> cos_a, sin_a, cos_b, sin_b;  // partial sums
  };
  Workspace workspace() const;

  // phi[i] = cos(pi c_i . s) for s in [0, 1]^d (values outside are used as
  // given). `phi` has size() values. Allocation-free.
  void features(std::span<const double> s, std::span<double> phi, Workspace& ws) const;

  // phi_i(s) computed directly with one std::cos, for tests.
  double feature_direct(int i, std::span<const double> s) const;

 private:
  int dims_;
  int order_;
  int size_;
  std::vector<uint8_t> coefficients_;  // size x dims
  std::vector<double> norms_;
};

}  // namespace baselines::sarsa
