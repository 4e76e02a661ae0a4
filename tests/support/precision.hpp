// precision.hpp — tests that cannot hold in the float build (CMake SCARP_REAL=float: the kernels compute in
// float32). Those asserting the original program's exact numbers, bitwise agreement with the double-precision
// reference scan, or double-precision round-off (lake at rest to 1e-15) are skipped there, and only there:
// in the default (double) build SCARP_SKIP_IN_FLOAT_BUILD does nothing.
#pragma once

#include <gtest/gtest.h>

#if defined(SCARP_REAL_FLOAT)
#define SCARP_SKIP_IN_FLOAT_BUILD(why) GTEST_SKIP() << "float build (SCARP_REAL=float): " << why
#else
#define SCARP_SKIP_IN_FLOAT_BUILD(why) static_cast<void>(0)
#endif
