// stage.h: the selective stage as a front end runs it (qsrpict -E): the guide read for the
// picture, the plan made (or the corners mode set up on the frame renderer), refinement (-Ed),
// the plan traced row by row, and afterwards the plan of what was traced.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/corners.h"
#include "selective/plan.h"
#include "selective/plan_picture_rows.h"
#include "selective/plan_render.h"
#include "selective/plan_stream.h"
#include "selective/refine_bands.h"

#include <atomic>
#include <functional>
#include <memory>

namespace qsr {

class Stage {
  public:
    using Emit = std::function<void(int row, const float* rgb, const uint8_t* sampled)>;

    // Opens the guide, which must have the picture's size, pixel for pixel (no resampling behind
    // the user's back): a user error naming it otherwise. The plan is made unit by unit as it is
    // traced, from the guide's rows around each unit (plan_stream.h), unless the caller asks for
    // the whole plan at once (`whole`). -Ed on a streamed quadtree is refined band by band
    // (refine_bands.h); the plan's pictures are written row by row in every format.
    Stage(const SelectiveOptions& o, int xres, int yres, bool whole = false);
    // A guide made by the caller (the traced guide, -Eg: trace_guide.h), checked the same way.
    Stage(const SelectiveOptions& o, rt::Guide guide, int xres, int yres, bool whole = false);
    // The same, read in bands (the traced guide from its temporary file: trace_guide_rows).
    Stage(const SelectiveOptions& o, std::unique_ptr<rt::GuideRows> rows, int xres, int yres, bool whole = false);

    const SelectiveOptions& options() const { return o_; }
    // Guide values that were NaN or infinite, read as 0 (no edge): the tool warns of them. Known
    // once the plan is made (make_plan reads every row of the guide).
    size_t guide_nonfinite() const { return rows_ ? rows_->nonfinite() : guide_.nonfinite; }
    bool corners() const { return o_.mode == Mode::Corners; }
    Plan& plan() { return plan_; }
    const Plan& plan() const { return plan_; }

    // Before the frame renderer is made: the corners mode is rpict's -ps plan, guided (corners.h).
    void configure(rt::FrameOptions& fo);
    // Makes the plan, its samples placed with -pj and the frame's seed; the corners mode records
    // what `frame` traces instead.
    // The plan's pictures (-Eq, -Ep), where they are written row by row, are written as it is
    // made here, recording `software`.
    void make_plan(rt::FrameRenderer& frame, double pj, uint64_t frame_seed, const std::string& software = "");
    // The plan's units, as render_units and the rays for another renderer (-Er, -Ec) take them.
    UnitSource& units();
    // Writes the plan's pictures (-Eq, -Ep) unless they were written as the plan was made; the
    // corners mode's once its render is done (finish).
    void write_pictures(const std::string& software);
    // Whether the plan's samples share the ambient cache through anchors (sparse_ambient.h):
    // a quadtree plan traced here, with -Ea above 0 and a cache to share.
    bool anchored(const rt::RenderOptions& ro, bool traced_here) const;
    // The plan's anchors are traced first, for the SparseAmbient that install_ambient puts in
    // place (a whole plan's are chosen there: choose_anchors).
    void share_ambient();
    // -Ed on the quadtree: traces every sample now (refine.h; a streamed plan band by band,
    // refine_bands.h, and render() emits its values). The corners mode refines as it traces,
    // and the other modes do not.
    bool refines() const { return o_.refine > 0 && !corners(); }
    void refine(const rt::FrameRenderer& frame, int threads, SampleHook* hook);
    // Traces the plan and emits rows first_row .. height-1 in order (sampled: null for full
    // pictures); `stop` (may be null) ends it early.
    void render(rt::FrameRenderer& frame, int threads, int first_row, const Emit& emit,
                const std::atomic<bool>* stop, SampleHook* hook);
    // The picture's rows done so far (read from another thread while render() runs).
    double rows_done(const rt::FrameRenderer& frame) const;
    // After render(): the corners mode's plan becomes what was traced (its pictures, written as it
    // traced, are put in place).
    void finish(const rt::FrameRenderer& frame);

  private:
    SelectiveOptions o_;
    rt::Guide guide_;                     // a guide held whole, for a whole plan
    std::unique_ptr<rt::GuideRows> rows_; // a guide read by bands, for the plan made as traced
    std::unique_ptr<PlanStream> stream_;
    std::unique_ptr<WholeUnits> whole_units_;
    std::unique_ptr<RefinedBands> refined_;  // -Ed on a streamed quadtree, once refined
    std::unique_ptr<PlanPictureRows> pictures_; // the corners mode's, drawn as its frame traces
    Plan plan_; // whole, or the stream's mode, size and count
    std::unique_ptr<CornersFill> corners_;
    void check_size(int w, int h, int xres, int yres) const;
    bool whole_plan(bool whole) const;
    bool pictures() const; // -Eq, -Ep
    double pj_ = 0;
    uint64_t seed_ = 0;
    PlanProgress progress_;
};

} // namespace qsr
