// examples/cli/test_runner_float.cpp: run_recorded_test instantiated for float.
#include "test_runner_impl.hpp"

template crush::test_result<float> crush::cli::run_recorded_test<float>(
    const crush::agglomerate<float>&, const crush::bond_strengths<float>&, const crush::test_setup<float>&,
    crush::cli::test_recorders<float>&, float&, float&);
