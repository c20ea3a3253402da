# The crush command-line program (examples/cli) and the numbered examples (examples/NN_*.cpp).
# CLI11 and nlohmann-json are used here only; the library headers never need them.
find_package(CLI11 2 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)

file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(crush_cli ${_cli_sources})
set_target_properties(crush_cli PROPERTIES OUTPUT_NAME crush)
target_link_libraries(crush_cli PRIVATE crush::crush CLI11::CLI11 nlohmann_json::nlohmann_json
                                        Threads::Threads)
target_compile_definitions(crush_cli PRIVATE CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
crush_target_warnings(crush_cli)

# Numbered examples: each examples/NN_name.cpp is a program; the test suite runs each one in a
# scratch directory so that none of them rots.
file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(_src IN LISTS _examples)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(example_${_name} ${_src})
  target_link_libraries(example_${_name} PRIVATE crush::crush Threads::Threads)
  target_compile_definitions(example_${_name} PRIVATE CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  crush_target_warnings(example_${_name})
  if(CRUSH_BUILD_TESTS)
    set(_dir ${CMAKE_CURRENT_BINARY_DIR}/run/${_name})
    file(MAKE_DIRECTORY ${_dir})
    add_test(NAME "example: ${_name} (fresh directory)"
             COMMAND ${CMAKE_COMMAND} -DDIR=${_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/fresh_dir.cmake)
    set_tests_properties("example: ${_name} (fresh directory)" PROPERTIES LABELS "example"
                         FIXTURES_SETUP "example_dir_${_name}")
    add_test(NAME "example: ${_name}" COMMAND example_${_name} WORKING_DIRECTORY ${_dir})
    set_tests_properties("example: ${_name}" PROPERTIES LABELS "example" TIMEOUT 600
                         FIXTURES_REQUIRED "example_dir_${_name}")
  endif()
endforeach()

# ---- MPI campaign driver (issue 7; only with -DCRUSH_BUILD_MPI=ON) ---------------------------
# crush-mpi runs `crush campaign` with the tests shared by MPI ranks; its test (label 'mpi')
# compares a 2-rank run with the threaded one (tests/cli/test_campaign.py, class TestMpi).
if(CRUSH_BUILD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_executable(crush_mpi cli/mpi/crush_mpi.cpp)
  set_target_properties(crush_mpi PROPERTIES OUTPUT_NAME crush-mpi)
  target_link_libraries(crush_mpi PRIVATE crush::crush CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
                                          MPI::MPI_CXX)
  target_compile_definitions(crush_mpi PRIVATE CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  crush_target_warnings(crush_mpi)
  if(CRUSH_BUILD_TESTS)
    find_program(CRUSH_MPI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
    if(NOT CRUSH_MPI_PYTHON)
      find_program(CRUSH_MPI_PYTHON NAMES python3 REQUIRED)
    endif()
    add_test(NAME "mpi: crush-mpi on 2 ranks writes the results of the threaded campaign"
      COMMAND ${CRUSH_MPI_PYTHON} ${PROJECT_SOURCE_DIR}/tests/cli/test_campaign.py -v TestMpi
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties("mpi: crush-mpi on 2 ranks writes the results of the threaded campaign" PROPERTIES
      LABELS "mpi" TIMEOUT 900
      ENVIRONMENT "CRUSH_BIN=$<TARGET_FILE:crush_cli>;CRUSH_MPI_BIN=$<TARGET_FILE:crush_mpi>;MPIEXEC=${MPIEXEC_EXECUTABLE};CRUSH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CRUSH_SANITIZED=$<BOOL:${CRUSH_SANITIZED}>")
  endif()
endif()
