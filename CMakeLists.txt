# crush: header-only, policy-based C++20 library for bonded-particle breakage statistics.
cmake_minimum_required(VERSION 3.25)

# The version lives in one place, include/crush/config.hpp; CMake reads it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/crush/config.hpp" _crush_version_lines
     REGEX "^#define CRUSH_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _crush_version_lines)
  string(REGEX REPLACE "^#define CRUSH_VERSION_([A-Z]+) ([0-9]+)$" "\\1;\\2" _pair "${_line}")
  list(GET _pair 0 _key)
  list(GET _pair 1 _value)
  set(_crush_version_${_key} ${_value})
endforeach()

project(crush
  VERSION ${_crush_version_MAJOR}.${_crush_version_MINOR}.${_crush_version_PATCH}
  DESCRIPTION "Bonded-particle breakage statistics: agglomerates, diametral tests, Weibull fits"
  HOMEPAGE_URL "https://example.invalid/crush"
  LANGUAGES CXX)

option(CRUSH_BUILD_TESTS "Build the crush test suite" ${PROJECT_IS_TOP_LEVEL})
option(CRUSH_BUILD_EXAMPLES "Build the examples and the crush command-line program" ${PROJECT_IS_TOP_LEVEL})
option(CRUSH_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(CRUSH_BUILD_MPI "Build the MPI campaign driver (needs an MPI implementation)" OFF)
option(CRUSH_NATIVE "Compile crush's own programs with -march=native (benchmarks)" OFF)
option(CRUSH_SANITIZED "This build runs under a sanitizer: long tests are shortened or skipped" OFF)
option(CRUSH_WARNINGS_AS_ERRORS "Treat warnings as errors in crush's own targets" ${PROJECT_IS_TOP_LEVEL})
option(CRUSH_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(crush INTERFACE)
add_library(crush::crush ALIAS crush)
target_compile_features(crush INTERFACE cxx_std_20)
target_include_directories(crush INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(crush INTERFACE Eigen3::Eigen Boost::headers)

# ---- installation and package ------------------------------------------------------------
install(TARGETS crush EXPORT crushTargets)
install(DIRECTORY include/crush DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(CRUSH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/crush)  # arch-independent: header-only
install(EXPORT crushTargets NAMESPACE crush:: DESTINATION ${CRUSH_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/crushConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/crushConfig.cmake
  INSTALL_DESTINATION ${CRUSH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/crushConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/crushConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/crushConfigVersion.cmake
        DESTINATION ${CRUSH_INSTALL_CMAKEDIR})

# ---- our own programs ----------------------------------------------------------------------
if(PROJECT_IS_TOP_LEVEL)
  # Every executable of the project lands in <build>/bin so that scripts and users find it.
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
include(cmake/CrushWarnings.cmake)

if(CRUSH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRUSH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CRUSH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CRUSH_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
elseif(CRUSH_BUILD_FUZZ)
  message(WARNING "CRUSH_BUILD_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: fuzz/ is skipped")
endif()
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND AND PROJECT_IS_TOP_LEVEL)
  add_subdirectory(docs)  # the `docs` target: API reference (Doxygen), not part of the default build
endif()
