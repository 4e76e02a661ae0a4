# embed_opencl.cmake — run with `cmake -P`: flattens an OpenCL source (inlining every #include "file" found
# relative to the including file, each file once) and writes it as a C++ string constant.
#   -DINPUT=<kernels/cl/sweep.cl> -DOUTPUT=<generated .cpp> -DSYMBOL=<C++ variable name>
set(_seen "")
function(_scarp_inline path out_var)
  get_filename_component(_abs "${path}" ABSOLUTE)
  list(FIND _seen "${_abs}" _idx)
  if(NOT _idx EQUAL -1)
    set(${out_var} "" PARENT_SCOPE)
    return()
  endif()
  list(APPEND _seen "${_abs}")
  get_filename_component(_dir "${_abs}" DIRECTORY)
  file(READ "${_abs}" _text)
  string(REGEX MATCHALL "#[ \t]*include[ \t]*\"[^\"]+\"" _includes "${_text}")
  foreach(_inc_line IN LISTS _includes)
    string(REGEX REPLACE "#[ \t]*include[ \t]*\"([^\"]+)\"" "\\1" _name "${_inc_line}")
    _scarp_inline("${_dir}/${_name}" _inc_text)
    string(REPLACE "${_inc_line}" "${_inc_text}" _text "${_text}")
  endforeach()
  set(_seen "${_seen}" PARENT_SCOPE)
  set(${out_var} "// ---- ${path}\n${_text}" PARENT_SCOPE)
endfunction()

_scarp_inline("${INPUT}" _source)
string(FIND "${_source}" ")scarp_cl\"" _bad)
if(NOT _bad EQUAL -1)
  message(FATAL_ERROR "embed_opencl: the source contains the raw-string delimiter")
endif()
file(WRITE "${OUTPUT}.tmp" "// Generated from ${INPUT} by cmake/embed_opencl.cmake. Do not edit.\n"
  "extern const char* const ${SYMBOL};\n"
  "const char* const ${SYMBOL} = R\"scarp_cl(${_source})scarp_cl\";\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
