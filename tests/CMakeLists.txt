# Tests: GoogleTest executables registered with CTest labels
#   unit        kernels/ and host functions called directly
#   regression  whole runs against analytic solutions, lab data and the original program's numbers
find_package(GTest REQUIRED)
include(GoogleTest)

# scarp_test(NAME LABEL src...) — one gtest executable, every TEST registered with the label.
function(scarp_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE scarp_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SCARP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SCARP_BINARY="$<TARGET_FILE:scarp>")
  add_dependencies(${name} scarp)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB regression_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)
foreach(src ${unit_tests})
  get_filename_component(stem ${src} NAME_WE)
  scarp_test(unit_${stem} unit ${src})
endforeach()
foreach(src ${regression_tests})
  get_filename_component(stem ${src} NAME_WE)
  scarp_test(regression_${stem} regression ${src})
endforeach()
