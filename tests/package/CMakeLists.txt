# Two outside projects consume crush: one through the installed package (find_package), one
# through add_subdirectory. Each is configured, built and run by a ctest test.
set(_work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME "package: find_package(crush CONFIG) on the installed package"
  COMMAND ${CMAKE_COMMAND}
    -DMODE=installed
    -DCRUSH_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCRUSH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/installed
    -DWORK_DIR=${_work}/installed
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME "package: add_subdirectory(crush)"
  COMMAND ${CMAKE_COMMAND}
    -DMODE=subdirectory
    -DCRUSH_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCRUSH_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subdirectory
    -DWORK_DIR=${_work}/subdirectory
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(
  "package: find_package(crush CONFIG) on the installed package"
  "package: add_subdirectory(crush)"
  PROPERTIES LABELS "package;no-sanitize" TIMEOUT 600)
