// test_main.cpp — the main of every test executable: GoogleTest plus the process-wide Kokkos runtime
// (initialised once per process, never by a backend).
#include <gtest/gtest.h>

#ifdef SCARP_HAVE_KOKKOS
#include "backends/kokkos/kokkos_backend.hpp"
#endif

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
#ifdef SCARP_HAVE_KOKKOS
  scarp::KokkosRuntime kokkos(argc, argv);
#endif
  return RUN_ALL_TESTS();
}
