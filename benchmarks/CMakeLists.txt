# Benchmarks. benchmarks/bm_*.cpp are Google Benchmark suites (linked with benchmark_main);
# every other benchmarks/*.cpp is a stand-alone benchmark program (studies that print ratios
# measured side by side in one run, write CSV and plots).
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src IN LISTS _bench_sources)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_definitions(${_name} PRIVATE CRUSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(_name MATCHES "^bm_")
    target_link_libraries(${_name} PRIVATE crush::crush benchmark::benchmark_main Threads::Threads)
  else()
    target_link_libraries(${_name} PRIVATE crush::crush Threads::Threads CLI11::CLI11
                                           nlohmann_json::nlohmann_json)
  endif()
  crush_target_warnings(${_name})
endforeach()
