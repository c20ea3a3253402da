# Compiles SOURCE and succeeds only if compilation FAILS with a diagnostic matching the regex
# given in the file's first line: "// expect-error: <regex>".
file(STRINGS ${SOURCE} _first LIMIT_COUNT 1)
if(NOT _first MATCHES "^// expect-error: (.+)$")
  message(FATAL_ERROR "${SOURCE}: first line must be '// expect-error: <regex>'")
endif()
set(_regex "${CMAKE_MATCH_1}")
set(_args -std=c++20 -fsyntax-only)
foreach(_inc IN LISTS INCLUDES)
  # /usr/include is the compiler's own: adding it again breaks #include_next in libstdc++.
  if(_inc AND NOT _inc STREQUAL "/usr/include")
    list(APPEND _args -isystem ${_inc})
  endif()
endforeach()
execute_process(COMMAND ${COMPILER} ${_args} ${SOURCE}
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(_rc EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled, but it must not")
endif()
if(NOT "${_out}${_err}" MATCHES "${_regex}")
  message(FATAL_ERROR "${SOURCE} failed to compile, but no diagnostic matches '${_regex}':\n${_err}")
endif()
message(STATUS "${SOURCE}: rejected as expected ('${_regex}')")
