// examples/cli/calibrate_run_double.cpp: `crush calibrate` for double (compiled apart from the other scalar type).
#include "calibrate_run_impl.hpp"

namespace crush::cli {
template int run_calibrate_command<double>(const calibrate_command&);
}
