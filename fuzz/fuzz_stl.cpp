// fuzz/fuzz_stl.cpp: the STL reader (ASCII and binary, crush/io/mesh_io.hpp) on arbitrary bytes,
// in double and float; accepted meshes go through the checks of fuzz_mesh.hpp.
#include "fuzz_mesh.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    crush::fuzz::check_mesh(crush::io::parse_stl<double>(bytes, "fuzz.stl"));
  } catch (const crush::input_error&) {
  }
  try {
    crush::fuzz::check_mesh(crush::io::parse_stl<float>(bytes, "fuzz.stl"));
  } catch (const crush::input_error&) {
  }
  return 0;
}
