cmake_minimum_required(VERSION 3.20)
project(scarp VERSION 0.1.0 LANGUAGES C CXX)

# scarp — a portable implementation of the Cliffs tsunami model.
# Bitwise reproducibility needs IEEE arithmetic exactly as written: no FMA contraction, no fast-math.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCARP_BUILD_TESTS "Build the test suite" ON)
option(SCARP_WITH_OPENCL "Build the OpenCL backend" ON)
option(SCARP_WITH_KOKKOS "Build the Kokkos backend" ON)
# Precision of the kernels (kernels/portable.h scarp_real) in every backend. double is the default and the
# only one that reproduces Cliffs bit for bit; float is for accelerator experiments (perf/RESULTS.md).
set(SCARP_REAL double CACHE STRING "Floating-point type of the kernels: double or float")
set_property(CACHE SCARP_REAL PROPERTY STRINGS double float)
if(NOT SCARP_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "SCARP_REAL must be double or float (got '${SCARP_REAL}')")
endif()
message(STATUS "scarp: kernels in ${SCARP_REAL}")
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
# MPI (issue 12, docs/mpi.md): one case over many ranks. On by default when OpenMPI and netCDF-C's MPI build (Debian
# libnetcdf-mpi-dev: NetCDF-4 parallel I/O through parallel HDF5) are both there; -DSCARP_WITH_MPI=OFF builds the
# one-process program. The MPI build links the MPI netCDF library in place of the serial one (same API, plus
# nc_create_par/nc_open_par): one process of it reads and writes every file the serial build does.
find_package(MPI COMPONENTS CXX QUIET)
pkg_check_modules(NETCDF_MPI QUIET netcdf-mpi)
if(MPI_CXX_FOUND AND NETCDF_MPI_FOUND AND EXISTS /usr/lib/x86_64-linux-gnu/netcdf/mpi/include/netcdf.h)
  set(scarp_mpi_default ON)
else()
  set(scarp_mpi_default OFF)
endif()
option(SCARP_WITH_MPI "Build with MPI domain decomposition (OpenMPI, netCDF-C MPI build)" ${scarp_mpi_default})
if(SCARP_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  pkg_check_modules(NETCDF_MPI REQUIRED netcdf-mpi)
  # netcdf-mpi.pc names /usr/include (the serial headers, NC_HAS_PARALLEL4 0): use the MPI build's own headers.
  find_path(SCARP_NETCDF_MPI_INCLUDE netcdf_par.h PATHS ${NETCDF_MPI_PREFIX}/include
            /usr/lib/x86_64-linux-gnu/netcdf/mpi/include NO_DEFAULT_PATH REQUIRED)
  find_library(SCARP_NETCDF_MPI_LIBRARY netcdf_mpi REQUIRED)
  add_library(scarp_netcdf INTERFACE)
  target_include_directories(scarp_netcdf INTERFACE ${SCARP_NETCDF_MPI_INCLUDE})
  target_link_libraries(scarp_netcdf INTERFACE ${SCARP_NETCDF_MPI_LIBRARY} MPI::MPI_CXX)
  add_library(PkgConfig::NETCDF ALIAS scarp_netcdf)
  message(STATUS "scarp: MPI build (${MPI_CXX_COMPILER}; netCDF ${SCARP_NETCDF_MPI_LIBRARY})")
else()
  pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
  message(STATUS "scarp: without MPI")
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)

# Flags every scarp target gets: warnings, and the floating-point discipline of docs/scheme.md.
add_library(scarp_flags INTERFACE)
# -fno-math-errno only stops sqrt from setting errno (same results, and lets it be inlined and vectorised).
target_compile_options(scarp_flags INTERFACE -Wall -Wextra -ffp-contract=off -fno-fast-math -fno-math-errno)
if(SCARP_WITH_MPI)
  target_compile_definitions(scarp_flags INTERFACE SCARP_WITH_MPI=1)
  target_link_libraries(scarp_flags INTERFACE MPI::MPI_CXX)
endif()
if(SCARP_REAL STREQUAL "float")
  target_compile_definitions(scarp_flags INTERFACE SCARP_REAL_FLOAT=1)
endif()
# AddressSanitizer and UndefinedBehaviorSanitizer over every scarp target and test (docs/reliability.md); any
# finding ends the program with an error. Build it in its own directory: -B build-sanitize -DSCARP_SANITIZE=ON.
option(SCARP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SCARP_SANITIZE)
  set(scarp_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(scarp_flags INTERFACE ${scarp_sanitize_flags})
  target_link_options(scarp_flags INTERFACE ${scarp_sanitize_flags})
  message(STATUS "scarp: ASan + UBSan build")
endif()
# libFuzzer targets (tests/fuzz, docs/reliability.md), clang only, in their own build directory: every scarp
# target gets the fuzzer's coverage and ASan + UBSan; the targets are built by `--target scarp_fuzz`.
option(SCARP_FUZZ "Build the libFuzzer targets (clang: CC=clang CXX=clang++)" OFF)
if(SCARP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SCARP_FUZZ needs clang (configure with CC=clang CXX=clang++ in a new build directory)")
  endif()
  set(scarp_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
  target_compile_options(scarp_flags INTERFACE ${scarp_fuzz_flags})
  target_link_options(scarp_flags INTERFACE -fsanitize=address,undefined)
endif()

# The layers (docs/architecture.md), one library each, so that the direction of the includes is enforced by
# the link: kernels/ (headers) <- scarp_backends <- scarp_host_core <- scarp_cliffs, scarp_native, scarp_tools
# <- the scarp program. scarp_lib is all of them, for the tests and perf/.

# backends/: the Backend interface, its implementations over kernels/ and their process-wide runtime. Includes
# nothing from host/.
add_library(scarp_backends STATIC
  backends/factory.cpp
  backends/runtime.cpp
  backends/openmp/openmp_backend.cpp
)
target_include_directories(scarp_backends PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scarp_backends PUBLIC scarp_flags OpenMP::OpenMP_CXX)

# host/core: grid, solver, boundary input, interpolation, start-up, the run engine (nest tree and its time loop),
# output-file lifetime, per-pass dumps.
file(GLOB scarp_host_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/core/*.cpp)
add_library(scarp_host_core STATIC ${scarp_host_core_sources})
target_link_libraries(scarp_host_core PUBLIC scarp_backends PkgConfig::NETCDF fmt::fmt)
# glibc's vector math library: the original Cliffs computes its latitude tangents with it (host/core/cliffs_tan.hpp).
find_library(SCARP_LIBMVEC mvec)
if(SCARP_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(scarp_host_core PUBLIC ${SCARP_LIBMVEC})
  target_compile_definitions(scarp_host_core PRIVATE SCARP_HAVE_LIBMVEC=1)
else()
  message(WARNING "scarp: libmvec not found: geographic grids use the scalar tan and may differ from Cliffs in the last bits")
endif()
target_compile_definitions(scarp_host_core PUBLIC SCARP_VERSION="${PROJECT_VERSION}"
  SCARP_BUILD_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} -ffp-contract=off"
  SCARP_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# host/cliffs: `scarp cliffs` (Cliffs' parameter file, input files and writers).
file(GLOB scarp_cliffs_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/cliffs/*.cpp)
add_library(scarp_cliffs STATIC ${scarp_cliffs_sources})
target_link_libraries(scarp_cliffs PUBLIC scarp_host_core)

# host/native: `scarp run` (case file, CF inputs and outputs) and `scarp convert-cliffs` (reads Cliffs' files).
file(GLOB scarp_native_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/native/*.cpp)
add_library(scarp_native STATIC ${scarp_native_sources})
target_link_libraries(scarp_native PUBLIC scarp_cliffs scarp_host_core CLI11::CLI11 tomlplusplus::tomlplusplus)

# host/tools: the companion tools and the demo.
file(GLOB scarp_tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/tools/*.cpp)
add_library(scarp_tools STATIC ${scarp_tool_sources})
target_link_libraries(scarp_tools PUBLIC scarp_cliffs scarp_host_core CLI11::CLI11)

add_library(scarp_lib INTERFACE)
target_link_libraries(scarp_lib INTERFACE scarp_native scarp_tools scarp_cliffs scarp_host_core scarp_backends)

# Optional backends, all compiled into the one binary.
if(SCARP_WITH_OPENCL)
  find_package(OpenCL REQUIRED)
  set(scarp_cl_generated ${CMAKE_CURRENT_BINARY_DIR}/generated/opencl_sweep_source.cpp)
  file(GLOB scarp_kernel_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.h
       ${CMAKE_CURRENT_SOURCE_DIR}/kernels/cl/*.cl)
  add_custom_command(OUTPUT ${scarp_cl_generated}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/kernels/cl/sweep.cl -DOUTPUT=${scarp_cl_generated}
            -DSYMBOL=scarp_opencl_sweep_source -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_opencl.cmake
    DEPENDS ${scarp_kernel_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_opencl.cmake
    COMMENT "Embedding the OpenCL kernel source")
  target_sources(scarp_backends PRIVATE backends/opencl/opencl_backend.cpp ${scarp_cl_generated})
  target_link_libraries(scarp_backends PUBLIC OpenCL::OpenCL)
  target_compile_definitions(scarp_backends PUBLIC SCARP_HAVE_OPENCL=1)
endif()
if(SCARP_WITH_KOKKOS)
  find_package(ScarpKokkos)
  if(NOT ScarpKokkos_FOUND)
    message(FATAL_ERROR "SCARP_WITH_KOKKOS is on but no Kokkos was found (install libtrilinos-kokkos-dev, set "
                        "Kokkos_ROOT to your own Kokkos, or configure with -DSCARP_WITH_KOKKOS=OFF)")
  endif()
  message(STATUS "scarp: Kokkos backend with ${ScarpKokkos_DESCRIPTION}")
  target_sources(scarp_backends PRIVATE backends/kokkos/kokkos_backend.cpp)
  target_link_libraries(scarp_backends PUBLIC scarp::kokkos)
  target_compile_definitions(scarp_backends PUBLIC SCARP_HAVE_KOKKOS=1)
endif()

add_executable(scarp host/main.cpp)
target_link_libraries(scarp PRIVATE scarp_lib CLI11::CLI11)
target_compile_definitions(scarp PRIVATE SCARP_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The Python package (python/, docs/python.md): the engine as the module scarp._engine, for Debian's python3,
# placed with the package's sources in build/python/scarp (PYTHONPATH=build/python imports it). The libraries are
# then compiled as position-independent code, to link into the module; -fno-semantic-interposition keeps the calls
# between their functions as direct (and inlinable) as in the program.
option(SCARP_WITH_PYTHON "Build the Python package scarp (pybind11)" ON)
if(SCARP_WITH_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(scarp_python_dir ${CMAKE_BINARY_DIR}/python)
    set_target_properties(scarp_backends scarp_host_core scarp_cliffs scarp_native scarp_tools PROPERTIES
                          POSITION_INDEPENDENT_CODE ON)
    target_compile_options(scarp_flags INTERFACE -fno-semantic-interposition)
    add_subdirectory(python)
    target_compile_definitions(scarp PRIVATE SCARP_PYTHON_DIR="${scarp_python_dir}")
  else()
    message(WARNING "scarp: pybind11 not found (scripts/setup installs pybind11-dev): the Python package and its "
                    "tests (label python) are left out")
  endif()
endif()

if(SCARP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCARP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Throughput benchmark runner (perf/README.md).
add_executable(scarp_bench perf/scarp_bench.cpp)
target_link_libraries(scarp_bench PRIVATE scarp_lib CLI11::CLI11)
target_include_directories(scarp_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Per-pass micro-benchmarks with Google Benchmark (perf/README.md).
find_package(benchmark REQUIRED)
add_executable(scarp_microbench perf/microbench.cpp)
target_link_libraries(scarp_microbench PRIVATE scarp_lib benchmark::benchmark)
target_include_directories(scarp_microbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
