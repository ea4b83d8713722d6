// base/dmath_avx.cpp: the 4-lane functions called from C++ (tests and
// benchmarks). The only file of the project compiled with -mavx; callers
// check dmath::has_avx() first.
#include <immintrin.h>
#include <sleef.h>

#include "base/dmath.h"

namespace dmath {

void cos35_x4(const double* in, double* out) {
  _mm256_storeu_pd(out, Sleef_cinz_cosd4_u35avx(_mm256_loadu_pd(in)));
}
void log35_x4(const double* in, double* out) {
  _mm256_storeu_pd(out, Sleef_cinz_logd4_u35avx(_mm256_loadu_pd(in)));
}
void exp_x4(const double* in, double* out) {
  _mm256_storeu_pd(out, Sleef_cinz_expd4_u10avx(_mm256_loadu_pd(in)));
}

void sincos35_x4(const double* in, double* sines, double* cosines) {
  const Sleef___m256d_2 r = Sleef_cinz_sincosd4_u35avx(_mm256_loadu_pd(in));
  _mm256_storeu_pd(sines, r.x);
  _mm256_storeu_pd(cosines, r.y);
}
void atan2_35_x4(const double* y, const double* x, double* out) {
  _mm256_storeu_pd(out, Sleef_cinz_atan2d4_u35avx(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
}

}  // namespace dmath
