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
    // The guide is read in bands as the frame renderer asks (rt::EdgeBands). With `keep`, what was
    // traced makes the plan pictures (-Eq, -Ep).
    CornersFill(rt::GuideRows& g, const SelectiveOptions& o, bool keep);
    CornersFill(const CornersFill&) = delete; // configure()'s split test refers to this object
    CornersFill& operator=(const CornersFill&) = delete;

    // The frame options of the guided -ps plan: grid, contrast test and the guide's split test.
    void configure(rt::FrameOptions& fo);
    // Keeps what the frame renderer traces, if asked to (call before it renders): drawn into
    // `pictures` band by band as the rows are written, or without them kept whole for fill(), a
    // flag a pixel and the cells (Stage always gives them now: every format is written by rows).
    void attach(rt::FrameRenderer& frame, PlanPictureRows* pictures);
    // Row `row` of the picture is written: the guide's bands above it are let go.
    void written(int row) { edges_.release_below(row - 2 * max_leaf_ - 1); }
    // The plan of what was traced, once the frame is rendered: the count, and if kept whole its
    // traced pixels and blocks.
    void fill(Plan& plan, const rt::FrameRenderer& frame) const;
    // Bands of the guide held at once so far, at most.
    size_t most_held() const { return edges_.most_held(); }

  private:
    rt::EdgeBands edges_;
    bool keep_;
    int width_, height_;
    int min_cell_, max_leaf_;
    double refine_;
    rt::FrameRecord record_;
    std::vector<uint8_t> traced_; // kept whole: a flag a pixel
    std::vector<rt::GridCell> cells_;
};

} // namespace qsr
