# libFuzzer targets (docs/reliability.md): configure with clang in a directory of its own,
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSCARP_FUZZ=ON, cmake --build build-fuzz --target scarp_fuzz
# and run each with its seed corpus: build-fuzz/tests/fuzz/run_fuzz.sh SECONDS (scripts/fuzz runs them all).
set(scarp_fuzz_targets fuzz_case_file fuzz_cliffs_params fuzz_cliffs_netcdf fuzz_cf_netcdf fuzz_convert_cliffs)
add_custom_target(scarp_fuzz)
foreach(name ${scarp_fuzz_targets})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE scarp_lib)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SCARP_FUZZ_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(scarp_fuzz ${name})
endforeach()
