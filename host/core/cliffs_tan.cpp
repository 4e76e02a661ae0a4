// cliffs_tan.cpp — see cliffs_tan.hpp.
#include "cliffs_tan.hpp"

#include <cmath>

#if defined(SCARP_HAVE_LIBMVEC) && defined(__x86_64__)
#include <emmintrin.h>
// glibc's libmvec, SSE variant of tan over two doubles (the symbol gfortran's vectoriser calls).
extern "C" __m128d _ZGVbN2v_tan(__m128d);
#define SCARP_VECTOR_TAN 1
#endif

namespace scarp {

bool cliffs_vector_tan_available() {
#ifdef SCARP_VECTOR_TAN
  return true;
#else
  return false;
#endif
}

std::vector<double> cliffs_loop_tan(const std::vector<double>& x) {
  std::vector<double> t(x.size());
  size_t k = 0;
#ifdef SCARP_VECTOR_TAN
  for (; k + 1 < x.size(); k += 2) _mm_storeu_pd(&t[k], _ZGVbN2v_tan(_mm_loadu_pd(&x[k])));
#endif
  for (; k < x.size(); ++k) t[k] = std::tan(x[k]);  // the loop's scalar remainder
  return t;
}

}  // namespace scarp
