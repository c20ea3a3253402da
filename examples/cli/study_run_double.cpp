// examples/cli/study_run_double.cpp: a `crush study` point in double (see study_run_impl.hpp).
#include "study_run_impl.hpp"

namespace crush::cli {
template point_outcome run_study_point<double>(const study_point&, const std::filesystem::path&);
}  // namespace crush::cli
