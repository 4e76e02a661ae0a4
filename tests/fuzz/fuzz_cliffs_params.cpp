// fuzz_cliffs_params.cpp — Cliffs' parameter-file reader (host/cliffs/cliffs_params.cpp): any bytes give the
// parameters or a scarp::Error.
#include "fuzz_support.hpp"
#include "host/cliffs/cliffs_params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = scarp_fuzz::write_input("params.txt", data, size);
  scarp_fuzz::expect_only_scarp_errors([&] { scarp::read_cliffs_params(path); });
  return 0;
}
