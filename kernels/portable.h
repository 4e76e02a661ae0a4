/* portable.h — the common subset of C99, OpenCL C 1.2 and C++17 that every kernels/ file uses.
 *
 * SCARP_FN      qualifier of every kernel-side function (inline, device-callable under Kokkos)
 * SCARP_GLOBAL  address space of arrays in device memory (__global in OpenCL C, empty elsewhere)
 * scarp_real    the floating-point type of state and grid (double unless SCARP_REAL_FLOAT is set: the CMake
 *               option SCARP_REAL=float)
 * SCARP_C(x)    a literal of type scarp_real
 * scarp_index   a signed 64-bit index into the 2-D arrays
 *
 * Bitwise parity between backends needs: no FMA contraction (host: -ffp-contract=off; OpenCL: the
 * pragma below), formulas evaluated exactly as parenthesised, and only + - * / sqrt in the hot path.
 */
#ifndef SCARP_PORTABLE_H
#define SCARP_PORTABLE_H

#if defined(__OPENCL_VERSION__)
#  if !defined(SCARP_REAL_FLOAT)
#    pragma OPENCL EXTENSION cl_khr_fp64 : enable
#  endif
#  pragma OPENCL FP_CONTRACT OFF
#  define SCARP_FN static inline
#  define SCARP_GLOBAL __global
typedef long scarp_index;
#else
#  if defined(SCARP_USE_KOKKOS_QUALIFIERS)
#    include <Kokkos_Macros.hpp>
#    define SCARP_FN KOKKOS_INLINE_FUNCTION
#  elif defined(__GNUC__)
/* always inlined: the vectorised loops of the OpenMP backend call the per-node forms, which must inline */
#    define SCARP_FN static inline __attribute__((always_inline))
#  else
#    define SCARP_FN static inline
#  endif
#  define SCARP_GLOBAL
#  if defined(SCARP_REAL_FLOAT) && !defined(__cplusplus)
#    include <tgmath.h> /* C99: sqrt, copysign of a float are the float functions (C++ and OpenCL C overload) */
#  else
#    include <math.h>
#  endif
typedef long long scarp_index;
#endif

#if defined(SCARP_REAL_FLOAT)
typedef float scarp_real;
#else
typedef double scarp_real;
#endif

/* A literal in kernel arithmetic: SCARP_C(0.25) has the type scarp_real, so that float arithmetic is not
 * promoted to double. Every literal the kernels use is exactly representable in float, so the double build
 * gets exactly the values (and bits) of the bare literals. */
#define SCARP_C(x) ((scarp_real)(x))

/* Constants of docs/scheme.md §1.2. Cliffs declares them double but initialises them from single-precision
 * literals, so their values are the float32 roundings; the casts below reproduce that exactly. */
#define SCARP_G ((scarp_real)9.8f)              /* gravity, m/s^2 (= 9.80000019073486328) */
#define SCARP_PI ((scarp_real)3.1415926536f)    /* pi as Cliffs has it (= 3.14159274101257324) */
#define SCARP_EARTH_R ((scarp_real)6371009.0)   /* Earth radius, m */
#define SCARP_SQRT2 ((scarp_real)1.41421356f)   /* sqrt(2) of the shoreline limiter (= 1.41421353816986084) */
#define SCARP_CLIFFS_FILL ((scarp_real)-1e32f)  /* Cliffs' "dry / never wet" fill value (not IEEE NaN) */
#define SCARP_NOT_ARRIVED ((scarp_real)-1e30f)  /* first-arrival time of a node not yet reached (not IEEE NaN) */

#endif /* SCARP_PORTABLE_H */
