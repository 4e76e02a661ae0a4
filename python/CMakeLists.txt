# The Python package scarp (docs/python.md), assembled in build/python: scarp/*.py from here, the engine module
# scarp/_engine (src/engine.cpp, pybind11) beside them, and pyproject.toml for `pip install build/python`.
pybind11_add_module(scarp_python_engine MODULE src/engine.cpp)
set_target_properties(scarp_python_engine PROPERTIES OUTPUT_NAME _engine
                      LIBRARY_OUTPUT_DIRECTORY ${scarp_python_dir}/scarp)
target_link_libraries(scarp_python_engine PRIVATE scarp_native scarp_host_core)

file(GLOB scarp_python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scarp/*.py)
set(scarp_python_stamp ${scarp_python_dir}/.copied)
add_custom_command(OUTPUT ${scarp_python_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${scarp_python_dir}/scarp
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${scarp_python_files} ${scarp_python_dir}/scarp/
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml ${scarp_python_dir}/
  COMMAND ${CMAKE_COMMAND} -E touch ${scarp_python_stamp}
  DEPENDS ${scarp_python_files} ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml
  COMMENT "Copying the Python package scarp into ${scarp_python_dir}")
add_custom_target(scarp_python ALL DEPENDS ${scarp_python_stamp} scarp_python_engine)
