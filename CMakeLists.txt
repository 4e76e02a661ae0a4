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

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)

# Flags every scarp target gets: warnings, and the floating-point discipline of numerics.md.
add_library(scarp_flags INTERFACE)
target_compile_options(scarp_flags INTERFACE -Wall -Wextra -ffp-contract=off -fno-fast-math)

# The numerics (kernels/), the backends and the backend-neutral host code, in one library that the
# program and the tests link.
# Native mode (host/native) and the companion tools (host/tools) are picked up by glob.
file(GLOB scarp_native_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/native/*.cpp)
file(GLOB scarp_tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/tools/*.cpp)
add_library(scarp_core STATIC
  ${scarp_native_sources}
  ${scarp_tool_sources}
  backends/factory.cpp
  backends/openmp/openmp_backend.cpp
  host/netcdf.cpp
  host/grid.cpp
  host/cliffs_params.cpp
  host/cliffs_inputs.cpp
  host/cliffs_outputs.cpp
  host/cliffs_run.cpp
  host/solver.cpp
  host/demo.cpp
)
target_include_directories(scarp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scarp_core PUBLIC scarp_flags OpenMP::OpenMP_CXX PkgConfig::NETCDF fmt::fmt CLI11::CLI11 tomlplusplus::tomlplusplus)
target_compile_definitions(scarp_core PUBLIC SCARP_VERSION="${PROJECT_VERSION}"
  SCARP_BUILD_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} -ffp-contract=off"
  SCARP_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

add_executable(scarp host/main.cpp)
target_link_libraries(scarp PRIVATE scarp_core CLI11::CLI11)
target_compile_definitions(scarp PRIVATE SCARP_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

if(SCARP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
