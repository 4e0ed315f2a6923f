// plan_render.h: a selective plan traced on N threads: its units split into chunks on the frame
// renderer's thread pool, rows handed out top down as soon as they are final, and the same
// picture for every thread count.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/plan.h"

#include <atomic>
#include <functional>
#include <vector>

namespace qsr {

// Told which sample a thread traces, around each trace (sparse_ambient.h).
class SampleHook {
  public:
    virtual ~SampleHook() = default;
    virtual void begin(const rt::Sample& s, bool first_pass) = 0;
    virtual void end() = 0;
    // Every sample of the pass (the first, or the rest) above picture row `row` is traced; the
    // pass's samples to come lie at or below it. Called in increasing order from one thread.
    virtual void rows_done(bool first_pass, int row) { (void)first_pass, (void)row; }
};

// Rows emitted so far, for a progress report read from another thread.
struct PlanProgress {
    std::atomic<int> rows_done{0};
};

// Traces the plan on `threads` threads and calls emit(row, rgb, sampled) for rows first_row ..
// height-1 in order from the calling thread; sampled is null for full pictures. A plan that
// refine_plan has traced is emitted from plan.traced_rgb. The picture does
// not depend on the number of threads. `stop` (may be null) ends it early between units.
void render_plan(const rt::FrameRenderer& frame, const Plan& plan, int threads, int first_row,
                 const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit,
                 const std::atomic<bool>* stop, PlanProgress* progress, SampleHook* hook = nullptr);

class UnitSource;

// The same over a plan's units as `src` makes them (plan_stream.h: made as they are asked for,
// or a whole plan's), in the memory of the units in flight.
void render_units(const rt::FrameRenderer& frame, UnitSource& src, int threads, int first_row,
                  const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit,
                  const std::atomic<bool>* stop, PlanProgress* progress, SampleHook* hook = nullptr);

// Traces `samples` (sorted by row, then column) into rgb (3 floats per pixel of a W x H picture,
// row 0 at the top) on `threads` threads, in chunks of kUnitRows rows and rt::kChunkWidth columns
// as render_plan traces a quadtree plan.
void trace_samples(const rt::FrameRenderer& frame, const std::vector<rt::Sample>& samples, int W, int H,
                   int threads, SampleHook* hook, std::vector<float>& rgb);

} // namespace qsr
