// examples/cli/campaign_run_double.cpp: `crush campaign --precision double` (see campaign_run_impl.hpp).
#include "campaign_run_impl.hpp"

namespace crush::cli {
template int run_campaign_command<double>(const campaign_command&);
}  // namespace crush::cli
