// corners.h: the corners mode (-Em corners): rpict's -ps plan with the quadtree's largest leaf as
// its grid, the guide splitting every cell that holds an edge (corners included) down to -En,
// and -Ed as -pt; the plan is made as the frame renderer traces, and filled in afterwards.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/edge_count.h"
#include "selective/plan.h"
#include "selective/plan_picture_rows.h"

namespace qsr {

class CornersFill {
  public:
    // The guide is read in bands as the frame renderer asks (rt::EdgeBands).
    CornersFill(rt::GuideRows& g, const SelectiveOptions& o);
    CornersFill(const CornersFill&) = delete; // configure()'s split test refers to this object
    CornersFill& operator=(const CornersFill&) = delete;

    // The frame options of the guided -ps plan: grid, contrast test and the guide's split test.
    void configure(rt::FrameOptions& fo);
    // Draws what the frame renderer traces into the plan pictures (-Eq, -Ep) band by band as the
    // rows are written (call before it renders).
    void attach(rt::FrameRenderer& frame, PlanPictureRows& pictures);
    // Row `row` of the picture is written: the guide's bands above it are let go.
    void written(int row) { edges_.release_below(row - 2 * max_leaf_ - 1); }
    // The plan of what was traced, once the frame is rendered: its count.
    void fill(Plan& plan, const rt::FrameRenderer& frame) const;
    // Bands of the guide held at once so far, at most.
    size_t most_held() const { return edges_.most_held(); }

  private:
    rt::EdgeBands edges_;
    int width_;
    int min_cell_, max_leaf_;
    double refine_;
    rt::FrameRecord record_;
};

} // namespace qsr
