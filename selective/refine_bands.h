// refine_bands.h: the quadtree's refinement (qsrpict -Ed) band by band, its leaves and traced
// values in temporary files, so that memory holds a few bands whatever the picture's height.
#pragma once
#include "rtrace_core/frame.h"
#include "rtrace_core/spill_file.h"
#include "selective/guide.h"
#include "selective/plan.h"
#include "selective/plan_render.h"
#include "selective/plan_stream.h"

#include <atomic>
#include <functional>
#include <memory>

namespace qsr {

class PlanPictureRows;

// refine_plan's refinement (refine.h) of a quadtree plan made as it is traced (PlanStream), with
// the same leaves, samples and values, and so the same picture: each pass is a sweep over bands
// of max(-Ex, kUnitRows) rows (no leaf crosses one) with the bands above and below at hand, the
// leaves it splits decided on the values the pass began with; the new samples are traced in the
// chunks and waves trace_samples uses, read from and written to temporary files a wave at a time.
// Between passes every band's leaves and sampled pixels with their values wait in an unlinked
// temporary file (rt::SpillFile: 16 bytes a leaf, 20 a sample).
class RefinedBands {
  public:
    using Emit = std::function<void(int row, const float* rgb, const uint8_t* sampled)>;
    // Traces the plan `units` makes (the anchors first, as render_units does), its leaves being
    // those of `guide` under o.qt, then refines it with contrast o.refine down to o.qt.min_leaf.
    RefinedBands(const rt::FrameRenderer& frame, UnitSource& units, rt::GuideRows& guide, const SelectiveOptions& o,
                 double pj, uint64_t frame_seed, int threads, SampleHook* hook = nullptr);
    ~RefinedBands();
    RefinedBands(const RefinedBands&) = delete;
    RefinedBands& operator=(const RefinedBands&) = delete;

    // Every sampled pixel, those the refinement added, and its passes (refine_plan's counts).
    uint64_t samples() const { return samples_; }
    uint64_t refined_samples() const { return refined_; }
    int passes() const { return passes_; }
    // Calls emit(row, rgb, sampled) for rows first_row .. height-1 in order: the traced values
    // (0 where nothing was traced) and 1 where a sample lies. `stop` (may be null) ends it early.
    void emit(int first_row, const Emit& emit, const std::atomic<bool>* stop, PlanProgress* progress) const;
    // Draws the refined leaves and the sampled pixels into `pictures`, band by band, and commits them.
    void draw(PlanPictureRows& pictures) const;
    // Bands held in memory at once so far, at most (for the tests: a few, whatever the height).
    size_t most_held() const { return most_held_; }

  private:
    struct Block;
    struct Reader;
    rt::GuideRows& guide_;
    SelectiveOptions o_;
    double pj_;
    uint64_t seed_;
    int width_, height_, block_rows_, blocks_;
    uint64_t samples_ = 0, refined_ = 0;
    int passes_ = 0;
    mutable size_t most_held_ = 0;
    // The state between passes: each band's leaves (none stored before the first pass, which
    // takes them from the guide) and sampled pixels with values; the samples the last pass added
    // (per wave of kUnitRows rows) and their traced values, in the same order.
    std::unique_ptr<rt::SpillFile> state_, fresh_, values_;
    bool leaves_from_guide_ = true;

    void trace_plan(const rt::FrameRenderer& frame, UnitSource& units, int threads, SampleHook* hook);
    bool sweep();
    void trace_fresh(const rt::FrameRenderer& frame, int threads, SampleHook* hook);
    Block read_block(Reader& rd, int b, bool leaves) const;
    void prepare(Block& blk) const;
};

} // namespace qsr
