# fuzz/: libFuzzer targets (clang only; -DCRUSH_BUILD_FUZZ=ON): the CSV, spheres/bonds, STL and
# OBJ readers, the Weibull fits, and the crush program's option parsing. scripts/fuzz.sh builds
# them in build-fuzz/ and runs each for a bounded number of executions on seeds from tests/data.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "fuzz/: libFuzzer needs clang (CMAKE_CXX_COMPILER=clang++); the fuzz targets are not built")
  return()
endif()

set(_crush_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

function(crush_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE crush::crush)
  crush_target_warnings(${name})
  # Clang's -Wconversion implies -Wsign-conversion, and GCC's loop pragmas are unknown to it.
  # -g1: line tables, enough for the sanitizers' stack traces; full debug info made the CLI
  # target's build the slow part of the CI fuzz step (as in the sanitizer presets).
  target_compile_options(${name} PRIVATE ${_crush_fuzz_flags} -g1 -Wno-sign-conversion -Wno-unknown-pragmas)
  target_link_options(${name} PRIVATE ${_crush_fuzz_flags})
endfunction()

crush_add_fuzzer(fuzz_csv fuzz_csv.cpp)
crush_add_fuzzer(fuzz_agglomerate_csv fuzz_agglomerate_csv.cpp)
crush_add_fuzzer(fuzz_stl fuzz_stl.cpp)
crush_add_fuzzer(fuzz_obj fuzz_obj.cpp)
crush_add_fuzzer(fuzz_weibull fuzz_weibull.cpp)

# The option parsing of the crush program: its CLI::App, built from the same sources as crush,
# except main() and the files that run a command (*_run_*.cpp): the harness stops before any
# command runs, and cli_commands_not_run.cpp defines those functions to abort if one ever does.
find_package(CLI11 2 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
file(GLOB _crush_cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/cli/*.cpp)
list(FILTER _crush_cli_sources EXCLUDE REGEX "/(main|[a-z]+_run(ner)?_(double|float))\\.cpp$")
crush_add_fuzzer(fuzz_cli fuzz_cli.cpp cli_commands_not_run.cpp ${_crush_cli_sources})
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(fuzz_cli PRIVATE CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
