// refine.h: beyond the paper (qsrpict -Ed): the quadtree refined by what its samples show, where
// the guide missed an edge.
#pragma once
#include "selective/plan.h"
#include "selective/plan_render.h"

namespace qsr {

// The guide can miss what the render shows (a soft shadow's true edge, light that the preview
// does not model), so after the quadtree's samples are traced, a leaf larger than min_leaf whose
// sample differs from the sample of a leaf it borders by more than `contrast` (rpict's -pt
// test, bigdiff) is split into its quadrants, each with its own sample, and the test is
// repeated on the new leaves until none splits. Traces every sample (the anchors first, as
// render_plan does) and leaves the values in plan.traced_rgb; the plan's leaves, samples and
// units are those of the refined tree. (The corners mode refines as it traces: corners.h.) The
// result depends on the guide, the options and the traced values only (not on the thread count,
// where the values do not). A plan made as it is traced is refined band by band instead, with
// the same result (refine_bands.h: what qsrpict runs; this is the whole plan's, and the tests').
void refine_plan(const rt::FrameRenderer& frame, Plan& plan, double contrast, int min_leaf, double pj,
                 uint64_t frame_seed, int threads, SampleHook* hook = nullptr);

} // namespace qsr
