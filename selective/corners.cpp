// corners.cpp: the corners mode's guided -ps plan and the plan of what it traced.
#include "selective/corners.h"

#include <algorithm>

namespace qsr {

CornersFill::CornersFill(rt::GuideRows& g, const SelectiveOptions& o, bool keep)
    : edges_(g, o.qt.threshold, std::max(8, o.qt.max_leaf)), keep_(keep), width_(g.width()), height_(g.height()),
      min_cell_(o.qt.min_leaf),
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

void CornersFill::attach(rt::FrameRenderer& frame, PlanPictureRows* pictures) {
    if (!keep_) return;
    const int W = width_;
    if (pictures) {
        record_.band = [pictures, W](int r0, int r1, const std::vector<uint8_t>& traced,
                                     const std::vector<rt::GridCell>& cells) {
            for (const rt::GridCell& c : cells) pictures->cell(c);
            for (int r = r0; r <= r1; ++r)
                for (int x = 0; x < W; ++x)
                    if (traced[static_cast<size_t>(r - r0) * W + x]) pictures->traced(x, r);
            pictures->written_below(r1 + 1); // the cells reach the next band's first row only
        };
    } else {
        traced_.assign(static_cast<size_t>(W) * height_, 0);
        record_.band = [this, W](int r0, int, const std::vector<uint8_t>& traced, const std::vector<rt::GridCell>& cells) {
            std::copy(traced.begin(), traced.end(), traced_.begin() + static_cast<std::ptrdiff_t>(r0) * W);
            cells_.insert(cells_.end(), cells.begin(), cells.end());
        };
    }
    frame.record(&record_);
}

void CornersFill::fill(Plan& plan, const rt::FrameRenderer& frame) const {
    plan.samples = frame.pixels_traced();
    if (traced_.empty()) return;
    plan.sampled = traced_;
    plan.adaptive.cells = cells_;
    plan.adaptive.traced = traced_;
}

} // namespace qsr
