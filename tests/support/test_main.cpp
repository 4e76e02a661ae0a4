// test_main.cpp — the main of every test executable: GoogleTest plus the process-wide backend runtime
// (Kokkos initialised once per process, never by a backend).
#include <gtest/gtest.h>

#include "backends/runtime.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  scarp::BackendRuntime runtime(argc, argv);
  return RUN_ALL_TESTS();
}
