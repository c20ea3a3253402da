// examples/cli/test_runner_double.cpp: run_recorded_test instantiated for double.
#include "test_runner_impl.hpp"

template crush::test_result<double> crush::cli::run_recorded_test<double>(
    const crush::agglomerate<double>&, const crush::bond_strengths<double>&, const crush::test_setup<double>&,
    crush::cli::test_recorders<double>&, double&, double&);
