// selective.h: qsrpict's selective modes: the plan a guide gives (quadtree, srpict's adaptive 4x4,
// the quadtree sampled at its leaves' corners, full), its rendering on N threads with rows handed out top down, and its pictures.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/sampling_plan.h"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace qsr {

enum class Mode { Quadtree, Adaptive, Corners, Full };
const char* mode_name(Mode m);

struct SelectiveOptions {
    std::string guide;          // -E: empty = not selective (rpict's own plan)
    Mode mode = Mode::Quadtree; // -Em
    rt::QuadtreeOptions qt;     // -Et -En -Ex (the threshold also drives the adaptive mode)
    int anchors = 16;           // -Ea: ambient anchor spacing in pixels (0 = the cache at every sample)
    double refine = 0.0;        // -Ed: split leaves (corners: cells) whose samples differ (0 = off)
    std::string quadtree_image; // -Eq: leaf outlines (Figure 3 of the paper)
    std::string samples_image;  // -Ep: 1 where a ray was traced
    bool any_given = false;     // an -E* option other than -E was given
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
    // Blocks interpolated from their corners: a full picture (adaptive, corners).
    bool interpolated() const { return mode == Mode::Adaptive || mode == Mode::Corners; }
    // A unit's rows are final once the next unit is traced too (interpolation reads the corner
    // row below).
    bool needs_next() const { return interpolated(); }
    bool sparse() const { return mode == Mode::Quadtree; }
    double fraction() const { return static_cast<double>(samples) / (static_cast<double>(width) * height); }
};

// The plan of a guide. The corners mode's is made as it is traced (rt::FrameOptions::split): its
// plan holds the mode and size only, and qsrpict fills in what was traced afterwards.
Plan make_plan(const rt::Guide& g, const SelectiveOptions& o, double pj, uint64_t frame_seed);

// Marks the plan's anchors for the ambient cache (sparse_ambient.h): in each spacing x spacing
// block of the picture, the sample of the largest leaf in it (the first in plan order among
// equals). They are traced in a first pass over the whole picture.
void choose_anchors(Plan& plan, int spacing);

class SampleHook;

// Beyond the paper (qsrpict -Ed): the guide can miss what the render shows (a soft shadow's true
// edge, light that the preview does not model), so after the quadtree's samples are traced, a
// leaf larger than min_leaf whose sample differs from the sample of a leaf it borders by more
// than `contrast` (rpict's -pt test, bigdiff) is split into its quadrants, each with its own
// sample, and the test is repeated on the new leaves until none splits. Traces every sample
// (the anchors first, as render_plan does) and leaves the values in plan.traced_rgb; the plan's
// leaves, samples and units are those of the refined tree. (The corners mode refines as it
// traces: FrameOptions::split.) The result depends on the guide, the
// options and the traced values only (not on the thread count, where the values do not).
void refine_plan(const rt::FrameRenderer& frame, Plan& plan, double contrast, int min_leaf, double pj,
                 uint64_t frame_seed, int threads, SampleHook* hook = nullptr);

// Told which sample a thread traces, around each trace (sparse_ambient.h).
class SampleHook {
  public:
    virtual ~SampleHook() = default;
    virtual void begin(const rt::Sample& s, bool first_pass) = 0;
    virtual void end() = 0;
};

// Traces the plan on `threads` threads and calls emit(row, rgb, sampled) for rows first_row ..
// height-1 in order from the calling thread; sampled is null for full pictures. A plan that
// refine_plan has traced is emitted from plan.traced_rgb. The picture does
// not depend on the number of threads. `stop` (may be null) ends it early between units.
struct PlanProgress {
    std::atomic<int> rows_done{0};
};
void render_plan(const rt::FrameRenderer& frame, const Plan& plan, int threads, int first_row,
                 const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit,
                 const std::atomic<bool>* stop, PlanProgress* progress, SampleHook* hook = nullptr);

// The plan's pictures: leaf (or block) outlines, and the traced pixels; one channel, 0 or 1.
std::vector<float> quadtree_picture(const Plan& plan);
std::vector<float> samples_picture(const Plan& plan);

} // namespace qsr
