// external.h: a selective plan traced by another renderer: the plan's rays out (-Er) as rtrace
// reads them, and their colours back in (-Ec) as rtrace -fa -ov writes them (patches/README.md).
#pragma once
#include "selective/plan.h"
#include "rtrace_core/view.h"

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace qsr {

// Writes one "ox oy oz dx dy dz" line per sample of the plan, in plan order (units in order, each
// by row then column), with the ray qsrpict would trace (View::ray at the sample's image point).
// As vwrays: with an aft clipping plane the direction's length is the distance to it (rtrace
// -ld), and a ray outside a fisheye is all zeros (rtrace gives it a zero value). Doubles are
// written with 17 significant digits, so they are read back exactly.
void write_plan_rays(std::ostream& out, const Plan& plan, const rt::View& view);
// Whether the plan's rays need rtrace -ld (the view has an aft clipping plane).
inline bool rays_need_limit(const rt::View& view) {
    return view.vaft > 0;
}

// Reads one colour per plan sample, in plan order: "r g b" lines (more white space, empty lines
// and a leading Radiance header are allowed, as rtrace -fa -ov writes them with or without -h).
// Returns 3 floats per sample. Errors are user errors "name:line: what" (name "<stdin>" for -).
std::vector<float> read_plan_colours(std::istream& in, const std::string& name, uint64_t samples);

// Emits rows first_row .. height-1 of the picture the colours give, exactly as render_plan emits
// a traced plan (the adaptive mode interpolates its blocks the same way).
void emit_plan_colours(
    const Plan& plan, const std::vector<float>& colours, int first_row,
    const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit);

} // namespace qsr
