// plan_header.cpp: a selective picture's GUIDE=, SAMPLING= and sample count lines.
#include "selective/plan_header.h"

#include <algorithm>
#include <cstdio>

namespace qsr {

std::vector<std::string> plan_header_lines(const SelectiveOptions& o, const Plan& plan, bool anchored) {
    std::vector<std::string> lines;
    char b[256];
    std::string name = o.guide_name(); // one header line, whatever the file is called
    std::replace(name.begin(), name.end(), '\n', ' ');
    lines.push_back("GUIDE= " + name);
    if (o.mode == Mode::Quadtree) {
        char ed[64] = "";
        if (o.refine > 0) std::snprintf(ed, sizeof ed, " -Ed %g", o.refine);
        std::snprintf(b, sizeof b, "SAMPLING= quadtree -Et %g -En %d -Ex %d%s%s", o.qt.threshold, o.qt.min_leaf,
                      o.qt.max_leaf, anchored ? (" -Ea " + std::to_string(o.anchors)).c_str() : "", ed);
    } else if (o.mode == Mode::Adaptive) {
        std::snprintf(b, sizeof b, "SAMPLING= adaptive -Et %g (4x4 blocks)", o.qt.threshold);
    } else if (o.mode == Mode::Corners) {
        char ed[64] = "";
        if (o.refine > 0) std::snprintf(ed, sizeof ed, " -Ed %g", o.refine);
        std::snprintf(b, sizeof b, "SAMPLING= corners -Et %g -En %d -Ex %d%s", o.qt.threshold, o.qt.min_leaf,
                      o.qt.max_leaf, ed);
    } else
        std::snprintf(b, sizeof b, "SAMPLING= full");
    lines.push_back(b);
    // The corners mode decides what it traces as it goes (its chunks' borders, -Ed).
    if (o.mode != Mode::Corners) {
        lines.push_back(std::string(plan.sparse() ? "SAMPLED_PIXELS= " : "TRACED_PIXELS= ") +
                        std::to_string(plan.samples));
        std::snprintf(b, sizeof b, "SAMPLED_FRACTION= %.4f", plan.fraction());
        lines.push_back(b);
    }
    return lines;
}

} // namespace qsr
