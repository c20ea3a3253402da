// examples/cli/calibrate_run_float.cpp: `crush calibrate` for float (compiled apart from the other scalar type).
#include "calibrate_run_impl.hpp"

namespace crush::cli {
template int run_calibrate_command<float>(const calibrate_command&);
}
