# Configures, builds and runs an outside consumer project of crush (cmake -P script).
# MODE=installed: install crush to a fresh prefix first and point CMAKE_PREFIX_PATH at it.
# MODE=subdirectory: the consumer adds crush's source tree with add_subdirectory.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    string(REPLACE ";" " " _cmd "${ARGN}")
    message(FATAL_ERROR "failed (${_rc}): ${_cmd}\n${_out}\n${_err}")
  endif()
  message(STATUS "${_out}")
endfunction()

set(_configure ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX})
if(MODE STREQUAL "installed")
  run(${CMAKE_COMMAND} --install ${CRUSH_BINARY_DIR} --prefix ${WORK_DIR}/prefix)
  if(NOT EXISTS ${WORK_DIR}/prefix/share/cmake/crush/crushConfig.cmake)
    message(FATAL_ERROR "the install did not write share/cmake/crush/crushConfig.cmake")
  endif()
  list(APPEND _configure -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
elseif(MODE STREQUAL "subdirectory")
  list(APPEND _configure -DCRUSH_SOURCE_DIR=${CRUSH_SOURCE_DIR})
else()
  message(FATAL_ERROR "MODE must be installed or subdirectory, got '${MODE}'")
endif()
run(${_configure})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 2)
run(${WORK_DIR}/build/consumer)
