// plan_header.h: the header lines that tell a selective picture's plan: the guide, the sampling
// mode with its options, and (where the plan is known before tracing) how many pixels it traces.
#pragma once
#include "selective/plan.h"

#include <string>
#include <vector>

namespace qsr {

// GUIDE=, SAMPLING= and, but for the corners mode (which decides what it traces as it goes: its
// count is in RENDER_STATS), SAMPLED_PIXELS= (a sparse picture) or TRACED_PIXELS= and
// SAMPLED_FRACTION=. `anchored`: the samples share the ambient cache through anchors (-Ea).
std::vector<std::string> plan_header_lines(const SelectiveOptions& o, const Plan& plan, bool anchored);

} // namespace qsr
