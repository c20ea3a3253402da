// crush/config.hpp: version, assertion macro and compile-time configuration of the library.
// No formulas here.
#pragma once

#define CRUSH_VERSION_MAJOR 0
#define CRUSH_VERSION_MINOR 1
#define CRUSH_VERSION_PATCH 0

#define CRUSH_STRINGIFY_IMPL(x) #x
#define CRUSH_STRINGIFY(x) CRUSH_STRINGIFY_IMPL(x)
#define CRUSH_VERSION_STRING                                                              \
  CRUSH_STRINGIFY(CRUSH_VERSION_MAJOR)                                                    \
  "." CRUSH_STRINGIFY(CRUSH_VERSION_MINOR) "." CRUSH_STRINGIFY(CRUSH_VERSION_PATCH)

// CRUSH_ASSERT(cond): checks an internal invariant in debug builds (NDEBUG unset) and costs
// nothing otherwise. It is for our own logic errors; user input is validated with exceptions.
#ifndef CRUSH_ASSERT
#ifdef NDEBUG
#define CRUSH_ASSERT(cond) ((void)0)
#else
#include <cstdio>
#include <cstdlib>
#define CRUSH_ASSERT(cond)                                                                \
  ((cond) ? (void)0                                                                       \
          : (std::fprintf(stderr, "crush: internal assertion failed: %s (%s:%d)\n", #cond, \
                          __FILE__, __LINE__),                                            \
             std::abort()))
#endif
#endif

namespace crush {

/// The library version as "major.minor.patch".
inline constexpr const char* version_string = CRUSH_VERSION_STRING;
inline constexpr int version_major = CRUSH_VERSION_MAJOR;  ///< incompatible API changes
inline constexpr int version_minor = CRUSH_VERSION_MINOR;  ///< compatible additions
inline constexpr int version_patch = CRUSH_VERSION_PATCH;  ///< fixes

}  // namespace crush

/// \namespace crush
/// The library: agglomerates (grains of bonded sub-spheres), bond-strength distributions, bond
/// and contact laws, failure criteria, solvers, the diametral compression test, Monte Carlo
/// campaigns and calibration. Names in `crush::detail` are internal.
///
/// \namespace crush::stats
/// Weibull statistics of strength samples: maximum likelihood and least squares fits, confidence
/// bounds (ASTM C1239 pivotal, Wald, bootstrap), goodness of fit, size effect and convergence.
///
/// \namespace crush::io
/// Reading and writing CSV tables, agglomerates (sphere and bond files), meshes and VTK frames.
