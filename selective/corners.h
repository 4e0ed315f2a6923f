// corners.h: the corners mode (-Em corners): rpict's -ps plan with the quadtree's largest leaf as
// its grid, the guide splitting every cell that holds an edge (corners included) down to -En,
// and -Ed as -pt; the plan is made as the frame renderer traces, and filled in afterwards.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/edge_count.h"
#include "selective/plan.h"

namespace qsr {

class CornersFill {
  public:
    CornersFill(const rt::Guide& g, const SelectiveOptions& o);
    CornersFill(const CornersFill&) = delete; // configure()'s split test refers to this object
    CornersFill& operator=(const CornersFill&) = delete;

    // The frame options of the guided -ps plan: grid, contrast test and the guide's split test.
    void configure(rt::FrameOptions& fo) const;
    // Keeps what the frame renderer traces (call before it renders).
    void attach(rt::FrameRenderer& frame) { frame.record(&record_); }
    // The plan of what was traced, once the frame is rendered: its traced pixels and blocks.
    void fill(Plan& plan, const rt::FrameRenderer& frame) const;

  private:
    rt::EdgeCount edges_;
    int min_cell_, max_leaf_;
    double refine_;
    rt::FrameRecord record_;
};

} // namespace qsr
