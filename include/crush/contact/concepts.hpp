// crush/contact/concepts.hpp: what the scene needs from a bond law and from an unbonded contact
// law (C++20 concepts). A law is a stateless kernel with separate parameter, per-pair constant and
// per-pair history types (the LAMMPS GRANULAR idea). No formulas here.
#pragma once

#include <crush/contact/failure.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/material.hpp>

#include <concepts>

namespace crush {

/// What a pair law returns for one step of one pair.
template <std::floating_point T>
struct pair_response {
  vec3<T> force1 = vec3<T>::Zero();   ///< N, on sphere 1 (sphere 2 gets -force1)
  vec3<T> torque1 = vec3<T>::Zero();  ///< N m, on sphere 1
  vec3<T> torque2 = vec3<T>::Zero();  ///< N m, on sphere 2
  failure_mode broke = failure_mode::intact;  ///< set on the step a bond breaks
  bool remove = false;                 ///< the pair no longer interacts: drop it
};

/// The linearised stiffness of a pair at its current state (for stability limits and linear
/// solvers): normal, shear, bending and twisting.
template <std::floating_point T>
struct pair_stiffness {
  T kn = 0;   ///< N/m
  T ks = 0;   ///< N/m
  T kr = 0;   ///< N m/rad
  T ktw = 0;  ///< N m/rad
};

/// A bond law: made from two materials, radii and the bond's two strengths (N); steps one bond
/// under a failure criterion; reports its energy, its linear stiffness and whether it still holds.
template <class L>
concept BondLaw = std::floating_point<typename L::value_type> &&
    requires { typename L::params_type; typename L::bond_type; typename L::state_type; } &&
    requires(const typename L::params_type& p, typename L::bond_type& b, typename L::state_type& s,
             const pair_kinematics<typename L::value_type>& k, typename L::value_type x,
             const material<typename L::value_type>& m) {
      { L::make_bond(m, x, m, x, x, x, p) } -> std::same_as<typename L::bond_type>;
      { L::make_state(k, p) } -> std::same_as<typename L::state_type>;
      { L::step(p, b, s, k, x, tension_or_shear{}) } -> std::same_as<pair_response<typename L::value_type>>;
      { L::elastic_energy(b, s, x) } -> std::convertible_to<typename L::value_type>;
      { L::stiffness(b, s) } -> std::same_as<pair_stiffness<typename L::value_type>>;
      { L::intact(s) } -> std::convertible_to<bool>;
    };

/// An unbonded contact law: no tension, no strength; removed when the spheres separate.
template <class L>
concept ContactLaw = std::floating_point<typename L::value_type> &&
    requires { typename L::params_type; typename L::contact_type; typename L::state_type; } &&
    requires(const typename L::params_type& p, const typename L::contact_type& c, typename L::state_type& s,
             const pair_kinematics<typename L::value_type>& k, typename L::value_type x,
             const material<typename L::value_type>& m) {
      { L::make_contact(m, x, m, x, p) } -> std::same_as<typename L::contact_type>;
      { L::make_state(k) } -> std::same_as<typename L::state_type>;
      { L::step(p, c, s, k, x) } -> std::same_as<pair_response<typename L::value_type>>;
      { L::elastic_energy(c, s, x) } -> std::convertible_to<typename L::value_type>;
      { L::stiffness(c, s, x) } -> std::same_as<pair_stiffness<typename L::value_type>>;
    };

}  // namespace crush
