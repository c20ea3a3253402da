// examples/cli/campaign_run_float.cpp: `crush campaign --precision float` (see campaign_run_impl.hpp).
#include "campaign_run_impl.hpp"

namespace crush::cli {
template int run_campaign_command<float>(const campaign_command&);
}  // namespace crush::cli
