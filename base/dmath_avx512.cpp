// base/dmath_avx512.cpp: the 8-lane functions called from C++ (tests and
// benchmarks). The only file of the project compiled with -mavx512f;
// callers check dmath::has_avx512() first.
#include <immintrin.h>
#include <sleef.h>

#include "base/dmath.h"

namespace dmath {

void cos35_x8(const double* in, double* out) {
  _mm512_storeu_pd(out, Sleef_cinz_cosd8_u35avx512fnofma(_mm512_loadu_pd(in)));
}
void log35_x8(const double* in, double* out) {
  _mm512_storeu_pd(out, Sleef_cinz_logd8_u35avx512fnofma(_mm512_loadu_pd(in)));
}
void exp_x8(const double* in, double* out) {
  _mm512_storeu_pd(out, Sleef_cinz_expd8_u10avx512fnofma(_mm512_loadu_pd(in)));
}

void sincos35_x8(const double* in, double* sines, double* cosines) {
  const Sleef___m512d_2 r = Sleef_cinz_sincosd8_u35avx512fnofma(_mm512_loadu_pd(in));
  _mm512_storeu_pd(sines, r.x);
  _mm512_storeu_pd(cosines, r.y);
}
void atan2_35_x8(const double* y, const double* x, double* out) {
  _mm512_storeu_pd(out, Sleef_cinz_atan2d8_u35avx512fnofma(_mm512_loadu_pd(y), _mm512_loadu_pd(x)));
}

}  // namespace dmath
