// examples/cli/study_run_float.cpp: a `crush study` point in float (see study_run_impl.hpp).
#include "study_run_impl.hpp"

namespace crush::cli {
template point_outcome run_study_point<float>(const study_point&, const std::filesystem::path&);
}  // namespace crush::cli
