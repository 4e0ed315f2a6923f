// corners.cpp: the corners mode's guided -ps plan and the plan of what it traced.
#include "selective/corners.h"

#include <algorithm>

namespace qsr {

CornersFill::CornersFill(rt::GuideRows& g, const SelectiveOptions& o)
    : edges_(g, o.qt.threshold, std::max(8, o.qt.max_leaf)), width_(g.width()), min_cell_(o.qt.min_leaf),
      max_leaf_(o.qt.max_leaf), refine_(o.refine) {}

void CornersFill::configure(rt::FrameOptions& fo) {
    fo.ps = max_leaf_;
    const int max_leaf = max_leaf_;
    fo.spacing_at = [&edges = edges_, min_cell = min_cell_, max_leaf](int xa, int ra, int xb, int rb) {
        return edges.any(xa, ra, xb, rb) ? min_cell : max_leaf;
    };
    fo.pt = refine_;
    fo.contrast = refine_ > 0;
    const int min_cell = min_cell_;
    fo.split = [&edges = edges_, min_cell](int xa, int ra, int xb, int rb) {
        return (xb - xa > min_cell || rb - ra > min_cell) && edges.any(xa, ra, xb + 1, rb + 1);
    };
}

void CornersFill::attach(rt::FrameRenderer& frame, PlanPictureRows& pictures) {
    const int W = width_;
    record_.band = [&pictures, W](int r0, int r1, const std::vector<uint8_t>& traced,
                                  const std::vector<rt::GridCell>& cells) {
        for (const rt::GridCell& c : cells) pictures.cell(c);
        for (int r = r0; r <= r1; ++r)
            for (int x = 0; x < W; ++x)
                if (traced[static_cast<size_t>(r - r0) * W + x]) pictures.traced(x, r);
        pictures.written_below(r1 + 1); // the cells reach the next band's first row only
    };
    frame.record(&record_);
}

void CornersFill::fill(Plan& plan, const rt::FrameRenderer& frame) const { plan.samples = frame.pixels_traced(); }

} // namespace qsr
