// crush/solve/features.hpp: compile-time switches of a DEM scene. A feature that is off has no
// state and costs no work (if constexpr, [[no_unique_address]]). No formulas here.
#pragma once

namespace crush {

/// What a scene models. Used as a template argument (a structural type), so each combination is
/// its own instantiation; only the combinations a program names are compiled.
struct scene_features {
  bool rotations = true;          ///< rotational degrees of freedom of the sub-spheres (YADE: always)
  bool unbonded_contacts = true;  ///< detect and resolve sphere-sphere contacts that are not bonds
  bool platen_friction = false;   ///< tangential springs and Coulomb friction at the platens
  bool gravity = false;           ///< body force m g along -z

  /// Equal when every switch is equal.
  friend constexpr bool operator==(const scene_features&, const scene_features&) = default;
};

/// The scene of the paper's YADE runs: rotations, unbonded frictional contacts, frictionless
/// platens, no gravity.
inline constexpr scene_features yade_features{true, true, false, false};

/// The least a bonded grain needs: translations and bonds only.
inline constexpr scene_features minimal_features{false, false, false, false};

namespace detail {
/// Stands in for the state of a feature that is off: no bytes with [[no_unique_address]].
struct absent {};
}  // namespace detail

}  // namespace crush
