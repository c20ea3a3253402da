// crush/core/random.hpp: seed streams and platform-independent uniform variates.
// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators").
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>
#include <random>

namespace crush {

/// The engine every crush component draws from. std::mt19937_64 is fully specified by the
/// C++ standard, so a seed gives the same stream on every platform and standard library.
using random_engine = std::mt19937_64;

/// One step of SplitMix64: advances `state` and returns a well-mixed 64-bit value.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);  // SplitMix64 increment (golden ratio)
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// The seed of stream `index` of the campaign with master seed `master`: a counter-based mix,
/// so stream k does not depend on how many streams were made before it, nor in which order.
constexpr std::uint64_t stream_seed(std::uint64_t master, std::uint64_t index) noexcept {
  std::uint64_t s = master;
  const std::uint64_t a = splitmix64(s);
  std::uint64_t t = a ^ (index * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  splitmix64(t);
  return splitmix64(t);
}

/// The engine of stream `index` of master seed `master`.
inline random_engine make_stream(std::uint64_t master, std::uint64_t index) {
  return random_engine(stream_seed(master, index));
}

/// A uniform variate in the open interval (0, 1) from one 64-bit draw, computed by integer
/// arithmetic so that it is the same on every platform (std::uniform_real_distribution is not).
/// The result is k + 1/2 over 2^b for b = digits - 1 bits, exactly representable in T.
template <std::floating_point T, class Engine>
T uniform01(Engine& engine) {
  static_assert(Engine::min() == 0 && Engine::max() == std::numeric_limits<std::uint64_t>::max(),
                "crush::uniform01 needs an engine of full 64-bit output (e.g. std::mt19937_64)");
  constexpr int bits = std::numeric_limits<T>::digits - 1 < 63 ? std::numeric_limits<T>::digits - 1 : 63;
  const std::uint64_t k = static_cast<std::uint64_t>(engine()) >> (64 - bits);
  constexpr T scale = T(1) / static_cast<T>(std::uint64_t{1} << bits);
  return (static_cast<T>(k) + T(0.5)) * scale;
}

}  // namespace crush
