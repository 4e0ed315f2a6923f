// plan.h: the selective modes' plans: what a guide says to trace (the paper's quadtree, srpict's
// adaptive 4x4, the quadtree sampled at its leaves' corners, full), in work units of whole rows.
#pragma once
#include "selective/adaptive_plan.h"
#include "selective/guide.h"
#include "selective/sampling_plan.h"
#include "rtrace_core/tile.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace qsr {

enum class Mode { Quadtree, Adaptive, Corners, Full };
const char* mode_name(Mode m);

struct SelectiveOptions {
    std::string guide;          // -E: empty = not selective (rpict's own plan) unless -Eg
    int trace_step = 0;         // -Eg: the guide traced by the core on this grid (trace_guide.h)
    std::string guide_image;    // -Eo: the guide traced, as a picture
    Mode mode = Mode::Quadtree; // -Em
    rt::QuadtreeOptions qt;     // -Et -En -Ex (the threshold also drives the adaptive mode)
    int anchors = 16;           // -Ea: ambient anchor spacing in pixels (0 = the cache at every sample)
    double refine = 0.0;        // -Ed: split leaves (corners: cells) whose samples differ (0 = off)
    double predict = 0.0;       // -Eb: the -ps plan's prediction test (rt::FrameOptions::predict; 0 = off)
    std::string quadtree_image; // -Eq: leaf outlines (Figure 3 of the paper)
    std::string samples_image;  // -Ep: 1 where a ray was traced
    bool any_given = false;     // an -E* option other than -E was given
    bool selective() const { return !guide.empty() || trace_step > 0; }
    // What the guide is, for reports and the GUIDE= line: -E's file or "traced -Eg S".
    std::string guide_name() const {
        return trace_step > 0 ? "traced -Eg " + std::to_string(trace_step) : guide;
    }
};

// What gets traced, in work units of whole rows (rows from the top).
struct Plan {
    Mode mode = Mode::Quadtree;
    int width = 0, height = 0;
    std::vector<rt::Leaf> leaves;      // quadtree
    rt::AdaptivePlan adaptive;         // adaptive and corners
    std::vector<uint8_t> sampled;      // width * height: 1 where a sample lands
    std::vector<int> unit_row;         // first row of each unit, then height
    std::vector<std::vector<rt::Sample>> unit_samples;
    // Samples traced in a first pass over the whole picture, before the rest (by unit, parallel
    // to unit_samples; empty: none). Their rays fill the ambient cache that the others read.
    std::vector<std::vector<uint8_t>> unit_first;
    uint64_t first_samples = 0;
    uint64_t samples = 0;
    // Set by refine_plan: every sample's value, already traced (3 floats per pixel, row 0 at the
    // top; unsampled pixels 0), the samples the refinement added and its passes.
    std::vector<float> traced_rgb;
    uint64_t refined_samples = 0;
    int refine_passes = 0;
    // Made unit by unit as it is traced (PlanStream, plan_stream.h): of the above only the mode,
    // the size and the counts are set.
    bool streamed = false;
    // Blocks interpolated from their corners: a full picture (adaptive, corners).
    bool interpolated() const { return mode == Mode::Adaptive || mode == Mode::Corners; }
    // A unit's rows are final once the next unit is traced too (interpolation reads the corner
    // row below).
    bool needs_next() const { return interpolated(); }
    bool sparse() const { return mode == Mode::Quadtree; }
    double fraction() const { return static_cast<double>(samples) / (static_cast<double>(width) * height); }
};

// The plan of a guide. The corners mode's is made as it is traced (corners.h): its plan holds
// the mode and size only, and CornersFill::fill() puts in what was traced afterwards.
Plan make_plan(const rt::Guide& g, const SelectiveOptions& o, double pj, uint64_t frame_seed);

// A tile's share of a quadtree plan (qsrpict -pr, -pT): the samples whose pixels lie in tile t
// (columns [x0, x1), rows [y0, y1) from the top). A leaf's one sample lies in one tile, so the
// tiles' samples together are the whole picture's, each traced once and with the ray it has in
// one process. The first-pass marks, the sampled map and the count follow.
void crop_plan(Plan& p, const rt::TileRect& t);

// Whether a tile traces sample s: the samples in the tile, and for the adaptive plan those within
// its 4-pixel grid step of it too, as an interpolated pixel takes its cell's corners from there
// (for a grid row, from the band above), so that the tile's pixels are the whole render's.
bool tile_traces(Mode mode, const rt::TileRect& t, const rt::Sample& s);

// Rows per work unit of the quadtree (and of refine_plan's passes): units are split into chunks
// of rt::kChunkWidth columns, the ambient cache's unit of sharing (FrameRenderer::run_chunks).
constexpr int kUnitRows = 8;

// The unit that holds picture row `row`.
size_t unit_of(const Plan& p, int row);

// Puts the samples into the plan's units (unit_row set) and sorts each unit by pixel, so that the
// order of tracing is a function of the plan alone; sets p.samples.
void distribute(Plan& p, std::vector<rt::Sample>&& all);

} // namespace qsr
