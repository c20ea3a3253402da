// fuzz/cli_commands_not_run.cpp: fuzz_cli links these instead of the CLI's *_run_*.cpp files.
// The harness stops every parse at the root's parse-complete callback (fuzz_cli.cpp), before any
// command runs, so the engines those files instantiate are never called: compiling them with
// clang, ASan and UBSan was more than half of the fuzz build. Should a command run anyway, that is
// a broken harness contract and aborts (libFuzzer keeps the input).
#include "fuzz_common.hpp"

#include "../examples/cli/calibrate_command.hpp"
#include "../examples/cli/campaign_command.hpp"
#include "../examples/cli/study_run.hpp"
#include "../examples/cli/test_runner.hpp"

#include <concepts>
#include <filesystem>

namespace crush::cli {

template <std::floating_point T>
int run_calibrate_command(const calibrate_command&) {
  crush::fuzz::fail("crush calibrate ran: the harness must stop after parsing");
}
template <std::floating_point T>
int run_campaign_command(const campaign_command&) {
  crush::fuzz::fail("crush campaign ran: the harness must stop after parsing");
}
template <std::floating_point T>
point_outcome run_study_point(const study_point&, const std::filesystem::path&) {
  crush::fuzz::fail("crush study ran: the harness must stop after parsing");
}
template <std::floating_point T>
test_result<T> run_recorded_test(const agglomerate<T>&, const bond_strengths<T>&, const test_setup<T>&,
                                 test_recorders<T>&, T&, T&) {
  crush::fuzz::fail("crush test ran: the harness must stop after parsing");
}

template int run_calibrate_command<double>(const calibrate_command&);
template int run_calibrate_command<float>(const calibrate_command&);
template int run_campaign_command<double>(const campaign_command&);
template int run_campaign_command<float>(const campaign_command&);
template point_outcome run_study_point<double>(const study_point&, const std::filesystem::path&);
template point_outcome run_study_point<float>(const study_point&, const std::filesystem::path&);
template test_result<double> run_recorded_test<double>(const agglomerate<double>&, const bond_strengths<double>&,
                                                       const test_setup<double>&, test_recorders<double>&, double&,
                                                       double&);
template test_result<float> run_recorded_test<float>(const agglomerate<float>&, const bond_strengths<float>&,
                                                     const test_setup<float>&, test_recorders<float>&, float&, float&);

}  // namespace crush::cli
