# The crush test suite: unit tests (Catch2 v2), header self-containment, static concept checks,
# compile-fail checks and the package-consumer tests. Everything is run by ctest.
find_package(Catch2 2 REQUIRED)
include(Catch)

# ---- unit tests: one executable per folder of tests/unit ----------------------------------
# A folder tests/unit/<area>/ becomes the executable test_<area>; its .cpp files are globbed,
# so adding a test file needs no CMake edit. Test data lives in tests/data.
file(GLOB _unit_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(_dir IN LISTS _unit_dirs)
  if(NOT IS_DIRECTORY ${_dir})
    continue()
  endif()
  get_filename_component(_area ${_dir} NAME)
  file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*.cpp)
  if(NOT _sources)
    continue()
  endif()
  set(_exe test_${_area})
  add_executable(${_exe} ${_sources})
  target_link_libraries(${_exe} PRIVATE crush::crush Catch2::Catch2WithMain)
  target_compile_definitions(${_exe} PRIVATE
    CRUSH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    $<$<BOOL:${CRUSH_SANITIZED}>:CRUSH_SANITIZED=1>)
  crush_target_warnings(${_exe})
  if(EXISTS ${_dir}/link.cmake)  # an area may need more (threads, ...): it says so here
    include(${_dir}/link.cmake)
  endif()
  catch_discover_tests(${_exe}
    TEST_PREFIX "${_area}: "
    PROPERTIES LABELS "unit;${_area}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# ---- the intrinsics paths of the batched bond set ------------------------------------------
# crush/solve/yade_cohesive_batch.hpp gathers with AVX2 + FMA intrinsics and scatters with
# AVX-512VL ones when the target has them, which a generic build never compiles. Where the
# compiler takes the flags and the machine that configures (and so runs) the tests has the
# features, the batch tests are built again with them: test_engine_<name>.
include(CheckCXXSourceRuns)
function(crush_batch_test_with name flags features)
  set(_check "1")
  foreach(_f IN LISTS features)
    string(APPEND _check " && __builtin_cpu_supports(\"${_f}\")")
  endforeach()
  string(REPLACE ";" " " CMAKE_REQUIRED_FLAGS "${flags}")
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return (${_check}) ? 0 : 1; }" CRUSH_HOST_HAS_${name})
  if(NOT CRUSH_HOST_HAS_${name})
    return()
  endif()
  set(_exe test_engine_${name})
  add_executable(${_exe} ${CMAKE_CURRENT_SOURCE_DIR}/unit/engine/test_batch.cpp)
  target_link_libraries(${_exe} PRIVATE crush::crush Catch2::Catch2WithMain)
  target_compile_definitions(${_exe} PRIVATE
    CRUSH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    $<$<BOOL:${CRUSH_SANITIZED}>:CRUSH_SANITIZED=1>)
  crush_target_warnings(${_exe})
  # GCC 12 warns falsely (maybe-uninitialized) inside its own AVX-512 intrinsics (as for CRUSH_NATIVE)
  target_compile_options(${_exe} PRIVATE ${flags} $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  catch_discover_tests(${_exe}
    TEST_PREFIX "engine (${name}): "
    PROPERTIES LABELS "unit;engine"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
crush_batch_test_with(avx2 "-mavx2;-mfma" "avx2;fma")
crush_batch_test_with(avx512 "-mavx2;-mfma;-mavx512f;-mavx512vl" "avx2;fma;avx512f;avx512vl")

# ---- every public header compiles on its own ----------------------------------------------
# One translation unit per header, each including it twice (include guard check), compiled
# with the project warnings as errors. The target is built by a ctest test, so a header that
# does not stand alone is a failing test, not only a broken build.
file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/crush/*.hpp)
set(_header_tus)
foreach(_h IN LISTS _headers)
  string(MAKE_C_IDENTIFIER ${_h} _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${_h}>\n#include <${_h}>\nint main() { return 0; }\n")
  list(APPEND _header_tus ${_tu})
endforeach()
add_library(crush_header_check OBJECT EXCLUDE_FROM_ALL ${_header_tus})
target_link_libraries(crush_header_check PRIVATE crush::crush)
crush_target_warnings(crush_header_check)
target_compile_options(crush_header_check PRIVATE -Werror)
include(ProcessorCount)
ProcessorCount(_ncpu)
if(_ncpu EQUAL 0)
  set(_ncpu 2)
endif()
add_test(NAME "headers: every public header compiles on its own"
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target crush_header_check --parallel ${_ncpu})
set_tests_properties("headers: every public header compiles on its own" PROPERTIES
  LABELS "static;no-sanitize" RUN_SERIAL TRUE)

# ---- static checks: concepts satisfied, templates instantiated for float/double/long double --
# Compile-time only (each main() returns 0), so a sanitized build skips them: instrumenting them
# finds nothing and made them the slowest part of the ASan/UBSan build (static_campaign.cpp alone:
# 178 CPU s at -O1 with ASan + UBSan, 72 s in the release build; docs/reliability.md).
file(GLOB _static_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/static/*.cpp)
if(CRUSH_SANITIZED)
  set(_static_sources)
endif()
foreach(_src IN LISTS _static_sources)  # one program per file: each is a translation unit with main()
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(test_${_name} ${_src})
  target_link_libraries(test_${_name} PRIVATE crush::crush)
  crush_target_warnings(test_${_name})
  target_compile_options(test_${_name} PRIVATE -Werror)
  add_test(NAME "static: ${_name} (concepts; float, double, long double instantiations)" COMMAND test_${_name})
  set_tests_properties("static: ${_name} (concepts; float, double, long double instantiations)"
    PROPERTIES LABELS "static")
endforeach()

# ---- compile-fail checks: a wrong policy must not compile, and the error names the concept --
# Each file in compile_fail/ starts with a line "// expect-error: <regex>".
file(GLOB _fail_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(_src IN LISTS _fail_sources)
  get_filename_component(_name ${_src} NAME_WE)
  add_test(NAME "compile_fail: ${_name}"
    COMMAND ${CMAKE_COMMAND}
      -DCOMPILER=${CMAKE_CXX_COMPILER}
      -DSOURCE=${_src}
      "-DINCLUDES=${PROJECT_SOURCE_DIR}/include;${_eigen_inc};${Boost_INCLUDE_DIRS}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/check.cmake)
  set_tests_properties("compile_fail: ${_name}" PROPERTIES LABELS "static;no-sanitize")
endforeach()

# ---- package consumers ----------------------------------------------------------------------
add_subdirectory(package)

# ---- command-line tests: tests/cli/test_*.py run the crush program (Python unittest) ---------
if(CRUSH_BUILD_EXAMPLES)
  find_program(CRUSH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT CRUSH_PYTHON)
    find_program(CRUSH_PYTHON NAMES python3 REQUIRED)
  endif()
  file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.py)
  foreach(_py IN LISTS _cli_tests)
    get_filename_component(_name ${_py} NAME_WE)
    add_test(NAME "cli: ${_name}"
      COMMAND ${CRUSH_PYTHON} ${_py} -v
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties("cli: ${_name}" PROPERTIES LABELS "cli" TIMEOUT 900
      ENVIRONMENT "CRUSH_BIN=$<TARGET_FILE:crush_cli>;CRUSH_SOURCE_DIR=${PROJECT_SOURCE_DIR};CRUSH_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};CRUSH_SANITIZED=$<BOOL:${CRUSH_SANITIZED}>")
  endforeach()
endif()
