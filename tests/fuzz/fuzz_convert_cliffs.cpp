// fuzz_convert_cliffs.cpp — `scarp convert-cliffs` (host/native/convert_cliffs.cpp): any bytes as the parameter file
// of Cliffs' slope-beach example (its grid and initial conditions beside it) give a case file or a scarp::Error.
#include "fuzz_support.hpp"
#include "host/native/convert_cliffs.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  for (const char* f : {"slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc"})
    scarp_fuzz::copy_data_file(std::string("bp01_analytic_beach/cliffs_inputs/") + f, f);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string dir = scarp_fuzz::scratch() + "/";
  const std::string params = scarp_fuzz::write_input("params.txt", data, size);
  scarp::native::ConvertOptions o;
  o.cliffs_args = {dir + "out/case", dir, "0", "solitary.0185", params};
  o.case_path = dir + "case.toml";
  scarp_fuzz::expect_only_scarp_errors([&] { scarp::native::convert_cliffs(o); });
  return 0;
}
