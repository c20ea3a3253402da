# The API reference from the headers, with Doxygen (Debian: apt-get install doxygen). Not part of
# the default build: `cmake --build BUILD --target docs`, then open BUILD/docs/api/html/index.html.
# Doxygen's warnings go to BUILD/docs/api/warnings.log.
set(CRUSH_DOXYGEN_OUT ${CMAKE_CURRENT_BINARY_DIR}/api)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
file(MAKE_DIRECTORY ${CRUSH_DOXYGEN_OUT})
add_custom_target(docs
  COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "API reference (Doxygen) -> ${CRUSH_DOXYGEN_OUT}/html/index.html"
  VERBATIM)

# The reference is complete: every public name is documented and Doxygen has nothing to say.
if(CRUSH_BUILD_TESTS)
  add_test(NAME "docs: the API reference builds without warnings"
    COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
            -DLOG=${CRUSH_DOXYGEN_OUT}/warnings.log -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doxygen.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("docs: the API reference builds without warnings" PROPERTIES LABELS docs)
endif()
