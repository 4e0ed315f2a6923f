// edge_count.cpp: the summed-area table of a guide's edge pixels.
#include "selective/edge_count.h"

#include <algorithm>

namespace rt {

EdgeCount::EdgeCount(const Guide& g, double threshold) : w_(g.width), h_(g.height) {
    sat_.assign(static_cast<size_t>(w_ + 1) * (h_ + 1), 0);
    const size_t stride = static_cast<size_t>(w_) + 1;
    for (int r = 0; r < h_; ++r) {
        uint32_t run = 0;
        for (int x = 0; x < w_; ++x) {
            run += g.at(x, r) > threshold ? 1 : 0;
            sat_[(r + 1) * stride + x + 1] = sat_[r * stride + x + 1] + run;
        }
    }
}

uint32_t EdgeCount::count(int x0, int r0, int x1, int r1) const {
    x0 = std::max(x0, 0), r0 = std::max(r0, 0);
    x1 = std::min(x1, w_), r1 = std::min(r1, h_);
    if (x1 <= x0 || r1 <= r0) return 0;
    const size_t stride = static_cast<size_t>(w_) + 1;
    return sat_[r1 * stride + x1] - sat_[r0 * stride + x1] - sat_[r1 * stride + x0] +
           sat_[r0 * stride + x0];
}

} // namespace rt
