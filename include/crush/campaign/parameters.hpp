// crush/campaign/parameters.hpp: the parameters that define a campaign's results, recorded in
// DIR/campaign.json and compared on resume; descriptions of test setups and strength laws.
#pragma once

#include <crush/campaign/concepts.hpp>
#include <crush/campaign/detail/json.hpp>
#include <crush/campaign/strengths.hpp>
#include <crush/core/error.hpp>
#include <crush/fixture/configured_test.hpp>
#include <crush/strength/distributions.hpp>

#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace crush {

/// A resumed campaign was given parameters that differ from the stored ones. The message names
/// the parameter and both values.
class campaign_mismatch : public invalid_argument {
 public:
  /// `what` is the whole message; `key`, `stored` and `given` the parameter and its two value texts.
  campaign_mismatch(const std::string& what, std::string key, std::string stored, std::string given)
      : invalid_argument(what), key_(std::move(key)), stored_(std::move(stored)), given_(std::move(given)) {}
  const std::string& key() const noexcept { return key_; }        ///< name of the parameter that differs
  const std::string& stored() const noexcept { return stored_; }  ///< stored text, "(absent)" when not stored
  const std::string& given() const noexcept { return given_; }    ///< given text, "(absent)" when not given

 private:
  std::string key_, stored_, given_;
};

/// An ordered list of named scalar values (JSON numbers, strings, booleans), each written with
/// its exact text: two parameter lists are the same campaign when every key has the same text.
class campaign_parameters {
 public:
  /// A JSON value: its kind and its exact text (internal JSON type, public for set_value and find).
  using value = detail::json_value;

  /// Sets `key` (replacing its value in place, or appending it) to a boolean, a number (a non-finite
  /// one as the string "nan", "inf" or "-inf"), or anything else converted to a string.
  template <class V>
  void set(const std::string& key, const V& v) {
    if constexpr (std::is_same_v<V, bool>)
      put(key, value::boolean(v));
    else if constexpr (std::is_arithmetic_v<V>)
      put(key, number_or_text(v));
    else
      put(key, value::string(std::string(v)));
  }
  /// Sets a value that was read from a file as is.
  void set_value(const std::string& key, value v) { put(key, std::move(v)); }

  /// The value of `key`, or nullptr if it is not there.
  const value* find(std::string_view key) const {
    for (const auto& [k, v] : items_)
      if (k == key) return &v;
    return nullptr;
  }
  /// The text of a value, "(absent)" if the key is not there.
  std::string text(std::string_view key) const {
    const value* v = find(key);
    return v ? v->text : std::string("(absent)");
  }
  /// The (key, value) pairs, in the order the keys were first set.
  const std::vector<std::pair<std::string, value>>& items() const noexcept { return items_; }
  std::size_t size() const noexcept { return items_.size(); }  ///< the number of keys

  /// A JSON object of the parameters, in their order.
  value to_json() const {
    value o = value::object();
    for (const auto& [k, v] : items_) o.members.emplace_back(k, v);
    return o;
  }
  /// The parameters of a JSON object of scalars (campaign.json).
  static campaign_parameters from_json(const value& o, const std::string& source) {
    if (o.type != value::kind::object) throw input_error(source, 0, 0, "'parameters' must be a JSON object");
    campaign_parameters p;
    for (const auto& [k, v] : o.members) {
      if (v.type == value::kind::array || v.type == value::kind::object)
        throw input_error(source, 0, 0, detail::cat("parameter '", k, "' must be a number, a string or a boolean"));
      p.items_.emplace_back(k, v);
    }
    return p;
  }

  /// The first difference between `stored` and `given`, in the order of `given` (then the keys
  /// only `stored` has), or nothing when they are the same campaign.
  static std::optional<campaign_mismatch> compare(const campaign_parameters& stored, const campaign_parameters& given,
                                                  std::string_view where) {
    auto mismatch = [&](const std::string& k, const std::string& s, const std::string& g) {
      return campaign_mismatch(
          detail::cat(where, ": parameter '", k, "' is ", s, " in the stored campaign but ", g,
                      " now; a resumed campaign must keep the parameters it was started with (use another "
                      "output directory for a new campaign)"),
          k, s, g);
    };
    for (const auto& [k, v] : given.items_) {
      const value* s = stored.find(k);
      if (!s) return mismatch(k, "(absent)", v.text);
      if (s->type != v.type || s->text != v.text) return mismatch(k, s->text, v.text);
    }
    for (const auto& [k, v] : stored.items_)
      if (!given.find(k)) return mismatch(k, v.text, "(absent)");
    return std::nullopt;
  }

 private:
  template <class V>
  static value number_or_text(V v) {
    if constexpr (std::is_floating_point_v<V>)
      if (!std::isfinite(v)) return value::string(detail::format_number(v));
    return value::number(v);
  }
  void put(const std::string& key, value v) {
    for (auto& [k, old] : items_)
      if (k == key) {
        old = std::move(v);
        return;
      }
    items_.emplace_back(key, std::move(v));
  }
  std::vector<std::pair<std::string, value>> items_;
};

// ---- descriptions of strength laws: what makes their draws ---------------------------------

/// Records a rectified_normal law as `prefix.law` = "rectified_normal" and its parameters (mu, sigma).
template <std::floating_point T>
void describe_distribution(const rectified_normal<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "rectified_normal");
  p.set(prefix + ".mu", d.mu);
  p.set(prefix + ".sigma", d.sigma);
}
/// Records a truncated_normal law as `prefix.law` = "truncated_normal" and its parameters (mu, sigma, lower).
template <std::floating_point T>
void describe_distribution(const truncated_normal<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "truncated_normal");
  p.set(prefix + ".mu", d.mu);
  p.set(prefix + ".sigma", d.sigma);
  p.set(prefix + ".lower", d.lower);
}
/// Records a weibull law as `prefix.law` = "weibull" and its parameters (shape, scale).
template <std::floating_point T>
void describe_distribution(const weibull<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "weibull");
  p.set(prefix + ".shape", d.shape);
  p.set(prefix + ".scale", d.scale);
}
/// Records a uniform law as `prefix.law` = "uniform" and its parameters (lower, upper).
template <std::floating_point T>
void describe_distribution(const uniform<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "uniform");
  p.set(prefix + ".lower", d.lower);
  p.set(prefix + ".upper", d.upper);
}
/// Records a constant law as `prefix.law` = "constant" and its parameters (value).
template <std::floating_point T>
void describe_distribution(const constant<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "constant");
  p.set(prefix + ".value", d.value);
}
/// Records a lognormal law as `prefix.law` = "lognormal" and its parameters (mu, sigma).
template <std::floating_point T>
void describe_distribution(const lognormal<T>& d, campaign_parameters& p, const std::string& prefix) {
  p.set(prefix + ".law", "lognormal");
  p.set(prefix + ".mu", d.mu);
  p.set(prefix + ".sigma", d.sigma);
}
/// Records the law held by a variant (declared here so that the concept below sees it).
template <class... Ds>
void describe_distribution(const std::variant<Ds...>& v, campaign_parameters& p, const std::string& prefix);

template <class D>
concept DescribedDistribution = requires(const D& d, campaign_parameters& p, const std::string& s) {
  describe_distribution(d, p, s);
};

template <class... Ds>
void describe_distribution(const std::variant<Ds...>& v, campaign_parameters& p, const std::string& prefix) {
  std::visit(
      [&](const auto& d) {
        if constexpr (DescribedDistribution<std::decay_t<decltype(d)>>)
          describe_distribution(d, p, prefix);
        else
          throw invalid_argument("campaign: a strength law in the variant has no describe_distribution(); set "
                                 "campaign_options::distribution_label");
      },
      v);
}

namespace detail {

template <class M>
void describe_strengths(const M& model, campaign_parameters& p, const std::string& label) {
  if (!label.empty()) p.set("strength.label", label);
  if constexpr (requires { model.normal; model.shear; }) {
    using N = std::decay_t<decltype(model.normal)>;
    using S = std::decay_t<decltype(model.shear)>;
    if constexpr (DescribedDistribution<N> && DescribedDistribution<S>) {
      describe_distribution(model.normal, p, "strength.normal");
      describe_distribution(model.shear, p, "strength.shear");
    } else if (label.empty()) {
      throw invalid_argument("campaign: the strength laws have no describe_distribution(); set "
                             "campaign_options::distribution_label to a text that identifies them (it is "
                             "stored and compared on resume)");
    }
  } else if constexpr (DescribedDistribution<M>) {
    if (label.empty()) describe_distribution(model, p, "strength");
    else {
      try {
        describe_distribution(model, p, "strength");
      } catch (const invalid_argument&) {  // a variant holding an undescribed law: the label says it
      }
    }
  } else if (label.empty()) {
    throw invalid_argument("campaign: the strength law has no describe_distribution(); set "
                           "campaign_options::distribution_label to a text that identifies it (it is stored "
                           "and compared on resume)");
  }
}

inline const char* to_string(bond_reference r) noexcept {
  return r == bond_reference::yade_stock ? "yade_stock" : "force_free";
}

}  // namespace detail

/// Every field of a test setup that changes a result, under "setup.".
template <std::floating_point T>
void describe_setup(const test_setup<T>& s, campaign_parameters& p) {
  p.set("setup.young", s.spheres.young);
  p.set("setup.poisson", s.spheres.poisson);
  p.set("setup.density", s.spheres.density);
  p.set("setup.friction_angle", s.spheres.friction_angle);
  p.set("setup.platen_young", s.platen_young);
  p.set("setup.failure", to_string(s.failure));
  p.set("setup.moments", s.moments);
  p.set("setup.seat", s.seat);
  p.set("setup.bond_reference", detail::to_string(s.reference));
  p.set("setup.solver", to_string(s.integrator));
  p.set("setup.damping", s.damping);
  if (s.integrator == integrator_kind::fire) {
    p.set("setup.fire.increment_strain", s.fire.increment_strain);
    p.set("setup.fire.force_tolerance", s.fire.force_tolerance);
    p.set("setup.fire.n_min", static_cast<std::uint64_t>(s.fire.n_min));
    p.set("setup.fire.f_inc", s.fire.f_inc);
    p.set("setup.fire.f_dec", s.fire.f_dec);
    p.set("setup.fire.alpha_start", s.fire.alpha_start);
    p.set("setup.fire.f_alpha", s.fire.f_alpha);
    p.set("setup.fire.dt_max_factor", s.fire.dt_max_factor);
    p.set("setup.fire.extrapolate", s.fire.extrapolate);
    p.set("setup.fire.committed_history", s.fire.committed_history);
    p.set("setup.fire.dynamic_avalanche", s.fire.dynamic_avalanche);
    p.set("setup.fire.avalanche_quiet_steps", static_cast<std::uint64_t>(s.fire.avalanche_quiet_steps));
    p.set("setup.fire.max_iterations", static_cast<std::uint64_t>(s.fire.max_iterations));
    p.set("setup.fire.max_avalanche", static_cast<std::uint64_t>(s.fire.max_avalanche));
  }
  if (s.integrator == integrator_kind::event) {
    p.set("setup.event.avalanche", s.event.avalanche == avalanche_rule::all_overloaded ? "all_overloaded" : "most_overloaded");
    p.set("setup.event.broken", s.event.broken == broken_bond_rule::contact ? "contact" : "removed");
    p.set("setup.event.loose", s.event.loose == loose_piece_rule::keep ? "keep" : "eject");
    p.set("setup.event.alpha_kr", s.event.alpha_kr);
    p.set("setup.event.alpha_ktw", s.event.alpha_ktw);
    p.set("setup.event.update", s.event.update == factor_update::refactorize ? "refactorize" : "low_rank");
    p.set("setup.event.refactor_every", static_cast<std::uint64_t>(s.event.refactor_every));
    p.set("setup.event.pivot_tolerance", s.event.pivot_tolerance);
    p.set("setup.event.stiffness_tolerance", s.event.stiffness_tolerance);
    p.set("setup.event.max_free_travel", s.event.max_free_travel);
    p.set("setup.event.throw_on_mechanism", s.event.throw_on_mechanism);
  }
  const test_options<T>& t = s.test;
  p.set("setup.velocity", t.velocity);
  p.set("setup.dt", t.dt);
  p.set("setup.dt_factor", t.dt_factor);
  p.set("setup.stop_drop", t.stop_drop);
  p.set("setup.split_fraction", t.split_fraction);
  p.set("setup.post_peak_travel", t.post_peak_travel);
  p.set("setup.max_strain", t.max_strain);
  p.set("setup.diameter", t.diameter);
  p.set("setup.max_steps", t.max_steps);
  p.set("setup.check_every", t.check_every);
  p.set("setup.break_flaws_at_onset",
        t.break_flaws_at_onset ? (*t.break_flaws_at_onset ? "true" : "false") : "solver_default");
  p.set("setup.check_stability", t.check_stability);
}

/// The name of a scalar type, as stored.
template <std::floating_point T>
constexpr const char* scalar_name() noexcept {
  if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else return "long double";
}

}  // namespace crush
