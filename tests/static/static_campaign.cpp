// Static checks of the campaigns: the strength models satisfy StrengthModel, and the campaign
// templates instantiate (every member) for float, double and long double.
#include <crush/campaign/campaign.hpp>
#include <crush/strength/distributions.hpp>

#include <variant>

namespace c = crush;

template <class T>
constexpr bool models_ok() {
  static_assert(c::StrengthModel<c::rectified_normal<T>>);
  static_assert(c::StrengthModel<std::variant<c::rectified_normal<T>, c::weibull<T>>>);
  static_assert(c::StrengthModel<c::strength_pair<c::rectified_normal<T>, c::lognormal<T>>>);
  static_assert(!c::StrengthModel<T>);
  static_assert(!c::StrengthModel<std::variant<c::rectified_normal<T>, int>>);
  static_assert(c::DescribedDistribution<c::truncated_normal<T>>);
  static_assert(c::DescribedDistribution<std::variant<c::uniform<T>, c::constant<T>>>);
  return true;
}
static_assert(models_ok<float>() && models_ok<double>() && models_ok<long double>());
static_assert(c::results_header.starts_with("index,seed,peak_force_N,sigma_Pa,displacement_at_peak_m,bonds_broken"));

#define CRUSH_INSTANTIATE_CAMPAIGN(T)                                                                          \
  template class c::particle_design<T>;                                                                        \
  template class c::result_store<T>;                                                                           \
  template class c::campaign_session<T>;                                                                       \
  template class c::progress_line<T>;                                                                          \
  template class c::campaign_runner<T, c::rectified_normal<T>>;                                                \
  template c::campaign_result<T> c::run_campaign<T, c::rectified_normal<T>, c::null_campaign_observer>(        \
      const c::particle_design<T>&, const c::rectified_normal<T>&, const c::test_setup<T>&,                    \
      const c::campaign_options&, c::null_campaign_observer&&);                                                \
  template c::campaign_summary<T> c::summarize_campaign<T>(std::vector<c::campaign_row<T>>, std::size_t, T,     \
                                                            std::size_t);                                      \
  template std::string c::format_result_row<T>(const c::campaign_row<T>&);                                    \
  template c::campaign_row<T> c::parse_result_row<T>(std::string_view, const std::string&, std::size_t);

CRUSH_INSTANTIATE_CAMPAIGN(float)
CRUSH_INSTANTIATE_CAMPAIGN(double)
CRUSH_INSTANTIATE_CAMPAIGN(long double)

int main() { return 0; }
