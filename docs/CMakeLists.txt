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
