// fuzz_case_file.cpp — the TOML case reader of `scarp run` (host/native/case_file.cpp, toml_reader.cpp): any bytes
// as a case file give a Case or a scarp::Error.
#include "fuzz_support.hpp"
#include "host/native/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = scarp_fuzz::write_input("case.toml", data, size);
  scarp_fuzz::expect_only_scarp_errors([&] { scarp::native::read_case(path); });
  return 0;
}
