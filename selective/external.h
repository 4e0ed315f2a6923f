// external.h: a selective plan traced by another renderer: the plan's rays out (-Er) as rtrace
// reads them, and their colours back in (-Ec) as rtrace -fa -ov writes them (patches/README.md).
#pragma once
#include "selective/plan.h"
#include "selective/plan_stream.h"
#include "rtrace_core/text_lines.h"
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
// The same, unit by unit as `units` makes them (plan_stream.h: a plan made as it is written, in
// the memory of a unit).
void write_plan_rays(std::ostream& out, UnitSource& units, const rt::View& view);
// Whether the plan's rays need rtrace -ld (the view has an aft clipping plane).
inline bool rays_need_limit(const rt::View& view) {
    return view.vaft > 0;
}

// Reads one colour per plan sample, in plan order: "r g b" lines (more white space, empty lines
// and a leading Radiance header are allowed, as rtrace -fa -ov writes them with or without -h).
// Returns 3 floats per sample. Errors are user errors "name:line: what" (name "<stdin>" for -).
std::vector<float> read_plan_colours(std::istream& in, const std::string& name, uint64_t samples);

// The same colours read one at a time, as the picture is written: next() gives the next sample's
// colour and finish() checks that none follow; the errors are read_plan_colours's, each thrown
// where it is met.
class ColourReader {
  public:
    ColourReader(std::istream& in, const std::string& name, uint64_t samples);
    void next(float* rgb);
    void finish();

  private:
    std::istream& in_;
    std::string name_;
    uint64_t samples_, got_ = 0;
    rt::TextLines lines_;
    // The next line of values (false at the end); a header's lines are checked and skipped.
    bool values(std::vector<std::string>& w);
    [[noreturn]] void fail(long line, const std::string& what) const;
};

// Emits rows first_row .. height-1 of the picture the colours give, exactly as render_plan emits
// a traced plan (the adaptive mode interpolates its blocks the same way).
void emit_plan_colours(
    const Plan& plan, const std::vector<float>& colours, int first_row,
    const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit);
// The same over the units of a plan as `units` makes them, the colours read as each unit is
// (next_colour: the next sample's, in plan order), in the memory of a few units.
void emit_unit_colours(
    UnitSource& units, const std::function<void(float* rgb)>& next_colour, int first_row,
    const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit);

} // namespace qsr
