/* ----------------------------------------------------------------------
   nearbed: AVX2 kernel of the batch drag correction for standard, A1, A2 (see
   nearbed_drag_batch.h). Compiled with -mavx2 -mfma; called only when the CPU has both.
   The laws are those of nearbed_drag_law.h with a^b written as exp(b log a).
---------------------------------------------------------------------- */

#include "nearbed_drag_batch.h"

#include <immintrin.h>

// glibc libmvec, AVX2 variants (vector function ABI names)
extern "C" __m256d _ZGVdN4v_exp(__m256d);
extern "C" __m256d _ZGVdN4v_log(__m256d);

namespace nearbed {
namespace drag {

namespace {

inline __m256d splat(double v) { return _mm256_set1_pd(v); }
inline __m256d vexp(__m256d x) { return _ZGVdN4v_exp(x); }
inline __m256d vlog(__m256d x) { return _ZGVdN4v_log(x); }

}  // namespace

int correction_batch_avx2(Model m, int n, const double *h_over_d, const double *re,
                          const Parameters &p, double *a)
{
  const int nvec = n - n % 4;
  const __m256d one = splat(1.0);
  for (int i = 0; i < nvec; i += 4) {
    const __m256d r = _mm256_loadu_pd(re + i);
    // Cheng (2009): log of the viscous base 1 + 0.27 Re, and the inertial term
    // 0.47 (Re/24)(1 - exp(-0.04 Re^0.38)); Re = 0: exp(0.38 log 0) = exp(-inf) = 0
    const __m256d log_base = vlog(_mm256_fmadd_pd(splat(kChengViscousCoeff), r, one));
    const __m256d re_pow = vexp(_mm256_mul_pd(splat(kChengDecayExponent), vlog(r)));
    const __m256d inertial = _mm256_mul_pd(
        _mm256_mul_pd(splat(kChengInertialCoeff / kStokesCdRe), r),
        _mm256_sub_pd(one, vexp(_mm256_mul_pd(splat(-kChengDecayCoeff), re_pow))));
    const __m256d viscous_exponent = splat(kChengViscousExponent);
    if (m == Model::Standard) {
      _mm256_storeu_pd(a + i, _mm256_add_pd(vexp(_mm256_mul_pd(viscous_exponent, log_base)), inertial));
      continue;
    }
    const __m256d hd_raw = _mm256_loadu_pd(h_over_d + i);
    // above hcut the free-particle law (an unclipped NaN h/D compares false: near-bed law)
    const __m256d far = _mm256_cmp_pd(hd_raw, splat(p.hcut), _CMP_GT_OQ);
    const int far_lanes = _mm256_movemask_pd(far);
    const bool any_far = far_lanes != 0;
    if (far_lanes == 0xF) {
      // all four above hcut: the free-particle law alone, the wall terms not evaluated
      _mm256_storeu_pd(a + i, _mm256_add_pd(vexp(_mm256_mul_pd(viscous_exponent, log_base)), inertial));
      continue;
    }
    // clip to contact; max_pd returns its second operand for NaN, as clip_height does
    const __m256d hd = _mm256_max_pd(hd_raw, splat(kContactHeight));
    const __m256d wall = _mm256_add_pd(one, _mm256_div_pd(splat(kWallCoeff),
                                        _mm256_sub_pd(_mm256_add_pd(hd, hd), splat(kWallShift))));
    __m256d g = _mm256_setzero_pd();
    if (m == Model::A1 || any_far)
      g = _mm256_add_pd(vexp(_mm256_mul_pd(viscous_exponent, log_base)), inertial);
    __m256d near_bed;
    if (m == Model::A1) {
      near_bed = _mm256_mul_pd(wall, g);
    } else {
      // xi = 1 - alpha exp(-beta1 h/D)(1 - exp(-beta2 Re))
      const __m256d xi = _mm256_sub_pd(one, _mm256_mul_pd(
          _mm256_mul_pd(splat(p.alpha), vexp(_mm256_mul_pd(splat(-p.beta1), hd))),
          _mm256_sub_pd(one, vexp(_mm256_mul_pd(splat(-p.beta2), r)))));
      const __m256d t1 = vexp(_mm256_mul_pd(_mm256_mul_pd(viscous_exponent, xi), log_base));
      near_bed = _mm256_mul_pd(wall, _mm256_add_pd(t1, inertial));
    }
    _mm256_storeu_pd(a + i, any_far ? _mm256_blendv_pd(near_bed, g, far) : near_bed);
  }
  return nvec;
}

}  // namespace drag
}  // namespace nearbed
