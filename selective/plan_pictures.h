// plan_pictures.h: a plan's pictures: its leaves' (or blocks') outlines (Figure 3 of the paper,
// -Eq) and the pixels it traces (-Ep).
#pragma once
#include "selective/plan.h"

#include <string>
#include <vector>

namespace qsr {

// The plan's pictures: leaf (or block) outlines, and the traced pixels; one channel, 0 or 1.
std::vector<float> quadtree_picture(const Plan& plan);
std::vector<float> samples_picture(const Plan& plan);

// Writes the pictures the options ask for (-Eq, -Ep; never over an existing file), each
// recording `software`, the command that made it.
void write_plan_pictures(const SelectiveOptions& o, const Plan& plan, const std::string& software);

} // namespace qsr
