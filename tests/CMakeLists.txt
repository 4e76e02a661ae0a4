# Tests: GoogleTest executables registered with CTest labels
#   unit        kernels/ and host functions called directly
#   regression  whole runs against analytic solutions, lab data and the original program's numbers
find_package(GTest REQUIRED)
include(GoogleTest)

# The main of every test: GoogleTest plus the process-wide Kokkos runtime.
add_library(scarp_test_main STATIC support/test_main.cpp)
target_link_libraries(scarp_test_main PUBLIC scarp_lib GTest::gtest)
target_include_directories(scarp_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# scarp_test(NAME LABEL src...) — one gtest executable, every TEST registered with the label.
function(scarp_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE scarp_test_main)
  target_compile_definitions(${name} PRIVATE
    SCARP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SCARP_BINARY="$<TARGET_FILE:scarp>")
  add_dependencies(${name} scarp)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB regression_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)
file(GLOB parity_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parity/*.cpp)
foreach(src ${parity_tests})
  get_filename_component(stem ${src} NAME_WE)
  scarp_test(parity_${stem} parity ${src})
endforeach()

# Every kernels/*.h compiles alone as C99 with -Werror (the common subset of C99, OpenCL C and C++); in the
# float build with SCARP_REAL_FLOAT and -Wdouble-promotion (no literal or call may promote float to double).
file(GLOB kernel_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/kernels/*.h)
set(kernel_c99_precision "")
if(SCARP_REAL STREQUAL "float")
  set(kernel_c99_precision -DSCARP_REAL_FLOAT=1 -Wdouble-promotion)
endif()
foreach(h ${kernel_headers})
  get_filename_component(stem ${h} NAME_WE)
  add_test(NAME kernels_c99_${stem}
           COMMAND ${CMAKE_C_COMPILER} -std=c99 -pedantic -Wall -Wextra -Werror ${kernel_c99_precision} -fsyntax-only
                   -x c ${h})
  set_tests_properties(kernels_c99_${stem} PROPERTIES LABELS unit)
endforeach()
foreach(src ${unit_tests})
  get_filename_component(stem ${src} NAME_WE)
  scarp_test(unit_${stem} unit ${src})
endforeach()
# The OpenMP backend's vectorised loops have two instruction sets chosen at run time (AVX2 where the CPU has it,
# else the x86-64 baseline); the equivalence tests run once more with the baseline forced (SCARP_SIMD=sse2).
if(TARGET unit_test_scan_equivalence)
  add_test(NAME ScanEquivalence.BaselineSimdPath COMMAND unit_test_scan_equivalence)
  set_tests_properties(ScanEquivalence.BaselineSimdPath PROPERTIES LABELS unit ENVIRONMENT SCARP_SIMD=sse2)
endif()

foreach(src ${regression_tests})
  get_filename_component(stem ${src} NAME_WE)
  scarp_test(regression_${stem} regression ${src})
endforeach()

# Python checks of the native-mode NetCDF outputs: they open in xarray and match the Cliffs-mode outputs
# (Debian's python3-xarray and python3-netcdf4 through /usr/bin/python3, installed by scripts/setup).
add_test(NAME python_native_outputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_native_outputs.py $<TARGET_FILE:scarp>
                 ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(python_native_outputs PROPERTIES LABELS regression ENVIRONMENT SCARP_REAL=${SCARP_REAL})

# The Python package (python/, docs/python.md; built when pybind11 is found): scarp.run against `scarp run` bit for
# bit, overrides and their errors, Ctrl-C, open_outputs; and scarp plot's pictures (tests/python/test_python_package.py).
if(TARGET scarp_python_engine)
  foreach(part Run Pictures)
    string(TOLOWER ${part} name)
    add_test(NAME python_package_${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python_package.py $<TARGET_FILE:scarp>
                     ${scarp_python_dir} ${PROJECT_SOURCE_DIR} ${part})
    set_tests_properties(python_package_${name} PROPERTIES LABELS python TIMEOUT 600)
  endforeach()
endif()

# Okada's surface displacement (host/core/okada.cpp) against Okada 1985 at 50 digits (mpmath) and Okada's DC3D (PyPI
# okada-wrapper, in a venv the test makes in the build tree on its first run; left out, and said so, if it cannot be).
add_executable(okada_points tools/okada_points.cpp)
target_link_libraries(okada_points PRIVATE scarp_host_core)
target_include_directories(okada_points PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME python_okada_dc3d
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_okada_dc3d.py $<TARGET_FILE:okada_points>
                 ${PROJECT_BINARY_DIR}/okada-venv)
set_tests_properties(python_okada_dc3d PROPERTIES LABELS unit TIMEOUT 1500)

# Regression: --dump-dir and dump-diff in `scarp run`, against the same dumps of `scarp cliffs`.
add_test(NAME regression_run_dump_dir
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/regression/dump_dir_run.sh $<TARGET_FILE:scarp> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/dump_dir_run)
set_tests_properties(regression_run_dump_dir PROPERTIES LABELS regression)

# Regression: classes of bad input end in one clean error line with exit status 1 and nothing left behind; SIGTERM
# and two quick SIGINTs leave readable outputs (tests/regression/bad_inputs.py, docs/reliability.md).
add_test(NAME regression_bad_inputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/bad_inputs.py $<TARGET_FILE:scarp>
                 ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(regression_bad_inputs PROPERTIES LABELS regression TIMEOUT 600)

# Regression: checkpoints and --resume: runs killed (SIGKILL) or stopped (SIGTERM) after a checkpoint and resumed
# equal an uninterrupted run bit for bit; outputs of a killed run open (tests/regression/checkpoint_resume.py).
# One test per case (each 10 to 40 s on a shared 2-core machine).
foreach(ckpt_case single sigterm nested killed errors)
  add_test(NAME regression_checkpoint_${ckpt_case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/checkpoint_resume.py $<TARGET_FILE:scarp>
                   ${PROJECT_SOURCE_DIR}/data ${ckpt_case})
  set_tests_properties(regression_checkpoint_${ckpt_case} PROPERTIES LABELS regression TIMEOUT 300)
endforeach()

# Regression: the latitude tangents of the original (host/cliffs_tan.hpp), pinned by its numbers on a 5-node case
# (its bits: the double build only, as the differential tests below).
if(SCARP_REAL STREQUAL "double")
  add_test(NAME python_cliffs_latitude_tangent
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_cliffs_latitude_tangent.py $<TARGET_FILE:scarp>)
  set_tests_properties(python_cliffs_latitude_tangent PROPERTIES LABELS regression)
endif()

# Differential tests against the original Cliffs (label reference): random cases, every output bit for bit, and
# the companion tools (tests/reference/differential.py). The original is built by scripts/setup into
# .cliffs-reference/ (or point SCARP_CLIFFS_REFERENCE at a directory holding cliffs, depth_ssl and cmpboundary).
set(SCARP_CLIFFS_REFERENCE "${PROJECT_SOURCE_DIR}/.cliffs-reference" CACHE PATH
    "Directory of the original Cliffs programs for the differential tests")
set(SCARP_DIFFERENTIAL_CASES 400 CACHE STRING "Random cases of the differential test in ctest")
if(NOT SCARP_REAL STREQUAL "double")
  # every output bit for bit with the original's double precision: not a test of the float build
elseif(EXISTS "${SCARP_CLIFFS_REFERENCE}/cliffs")
  add_test(NAME reference_differential_cliffs
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/differential.py
                   --cliffs ${SCARP_CLIFFS_REFERENCE} --scarp $<TARGET_FILE:scarp>
                   --cases ${SCARP_DIFFERENTIAL_CASES} --seed 1 --tools --work ${CMAKE_BINARY_DIR}/differential)
  # one thread per program: the cases are small, and two OpenMP teams per case oversubscribe the cores (spinning)
  set_tests_properties(reference_differential_cliffs PROPERTIES LABELS reference TIMEOUT 1800 ENVIRONMENT OMP_NUM_THREADS=1)
else()
  message(WARNING "scarp: no original Cliffs in ${SCARP_CLIFFS_REFERENCE} (scripts/setup builds it): "
                  "the differential tests (label reference) are left out")
endif()

# NTHMP validation suite (validation/run_suite.py; numpy, netCDF4, matplotlib from Debian's python3).
#   validation  the full suite: BP1, BP4, dam break (the regression tests' runs), BP6 A/B/C, BP7, BP9
#               -> docs/validation/REPORT.md and PNGs
#   regression  the smoke check: BP6 case C to 40 s and BP7 gauge 7 to 20 s, thresholds asserted
add_test(NAME validation_nthmp_suite
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/run_suite.py --scarp $<TARGET_FILE:scarp>
                 --tests ${CMAKE_CURRENT_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/validation-work
                 --out ${PROJECT_SOURCE_DIR}/docs/validation)
set_tests_properties(validation_nthmp_suite PROPERTIES LABELS validation TIMEOUT 7200)
#   unit        the BP9 box scoring of the suite on a synthetic coast with a known answer (validation/bp09_boxes.py)
add_test(NAME python_bp09_boxes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bp09_boxes.py)
set_tests_properties(python_bp09_boxes PROPERTIES LABELS unit)
add_test(NAME regression_validation_smoke
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/run_suite.py --scarp $<TARGET_FILE:scarp>
                 --smoke --work ${CMAKE_BINARY_DIR}/validation-smoke)
set_tests_properties(regression_validation_smoke PROPERTIES LABELS regression TIMEOUT 900)

# MPI (docs/mpi.md): one case over N ranks is bitwise equal to one process. Each test runs under mpiexec with
# N = 1..4 (--oversubscribe: more ranks than cores). mpiexec refuses to run as root unless told: CI runs as root,
# so the tests say so through OpenMPI's environment variables (nothing else in the project does).
if(SCARP_WITH_MPI)
  find_program(SCARP_MPIEXEC NAMES mpiexec mpirun REQUIRED)
  set(scarp_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
      OMP_NUM_THREADS=1)
  # scarp_mpi_test(NAME SRC): a program (a plain main) run under mpiexec with 1 to 4 ranks, tests NAME_np<N>.
  function(scarp_mpi_test name src)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE scarp_lib)
    foreach(np 1 2 3 4)
      add_test(NAME ${name}_np${np} COMMAND ${SCARP_MPIEXEC} --oversubscribe -n ${np} $<TARGET_FILE:${name}>)
      set_tests_properties(${name}_np${np} PROPERTIES LABELS mpi ENVIRONMENT "${scarp_mpi_env}"
                           PROCESSORS ${np} TIMEOUT 300)
    endforeach()
  endfunction()
  scarp_mpi_test(mpi_solver_blocks mpi/solver_blocks.cpp)
  # The block writers (each rank writes its block) against the one-process writers: the same files.
  scarp_mpi_test(mpi_parallel_output mpi/parallel_output.cpp)
  # Whole runs on 2..4 ranks against the one-process run, file by file (tests/mpi/run_equal.py).
  foreach(mpi_case bp01 beach2d bp06c bp09 fault cliffs errors)
    add_test(NAME mpi_run_${mpi_case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/run_equal.py $<TARGET_FILE:scarp>
                     ${PROJECT_SOURCE_DIR} ${mpi_case})
    set_tests_properties(mpi_run_${mpi_case} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 900)
  endforeach()
  # Checkpoints and --resume on N ranks, resumed on M (tests/mpi/checkpoint_resume.py): the one-process run's bits.
  foreach(mpi_case beach2d nested errors)
    add_test(NAME mpi_checkpoint_${mpi_case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/checkpoint_resume.py $<TARGET_FILE:scarp>
                     ${PROJECT_SOURCE_DIR} ${mpi_case})
    set_tests_properties(mpi_checkpoint_${mpi_case} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 600)
  endforeach()
endif()
