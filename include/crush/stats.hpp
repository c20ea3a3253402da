// crush/stats.hpp: the umbrella header of the Weibull statistics (estimators, bounds, fit quality,
// size effect, convergence). Formulas and their sources are in each header and in docs/weibull.md.
#pragma once

#include <crush/stats/bootstrap.hpp>
#include <crush/stats/bounds.hpp>
#include <crush/stats/concepts.hpp>
#include <crush/stats/convergence.hpp>
#include <crush/stats/goodness_of_fit.hpp>
#include <crush/stats/kolmogorov.hpp>
#include <crush/stats/least_squares.hpp>
#include <crush/stats/mle.hpp>
#include <crush/stats/size_effect.hpp>
#include <crush/stats/survival.hpp>
#include <crush/stats/weibull_fit.hpp>
#include <crush/stats/weibull_sample.hpp>
