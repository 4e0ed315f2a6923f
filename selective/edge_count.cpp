// edge_count.cpp: the summed-area table of a guide's edge pixels.
#include "selective/edge_count.h"

#include <algorithm>

namespace rt {

EdgeCount::EdgeCount(const Guide& g, double threshold) : w_(g.width), h_(g.height) {
    sat_.assign(static_cast<size_t>(w_ + 1) * (h_ + 1), 0);
    const size_t stride = static_cast<size_t>(w_) + 1;
    for (int r = 0; r < h_; ++r) {
        const float* in = &g.v[static_cast<size_t>(r) * w_];
        const uint32_t* above = &sat_[static_cast<size_t>(r) * stride + 1];
        uint32_t* out = &sat_[static_cast<size_t>(r + 1) * stride + 1];
        uint32_t run = 0;
        for (int x = 0; x < w_; ++x) {
            run += in[x] > threshold ? 1 : 0;
            out[x] = above[x] + run;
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

EdgeBands::EdgeBands(GuideRows& g, double threshold, int band_rows)
    : g_(g), threshold_(threshold), rows_(std::max(1, band_rows)) {}

std::unique_ptr<EdgeCount> EdgeBands::read(int b) {
    const int r0 = b * rows_, r1 = std::min(g_.height(), r0 + rows_);
    return std::make_unique<EdgeCount>(g_.band(r0, r1), threshold_);
}

uint32_t EdgeBands::count(int x0, int r0, int x1, int r1) {
    r0 = std::max(r0, 0), r1 = std::min(r1, g_.height());
    if (r1 <= r0 || x1 <= x0) return 0;
    const int b0 = r0 / rows_, b1 = (r1 - 1) / rows_;
    const bool keep = b1 - b0 < 2;
    std::lock_guard<std::mutex> lk(mu_);
    uint32_t n = 0;
    for (int b = b0; b <= b1; ++b) {
        // Each band's table counts its own rows (clipped): the sum is the whole table's count.
        const int off = b * rows_;
        auto it = bands_.find(b);
        if (it != bands_.end()) {
            n += it->second->count(x0, r0 - off, x1, r1 - off);
        } else if (keep) {
            std::unique_ptr<EdgeCount>& e = bands_[b];
            e = read(b);
            most_held_ = std::max(most_held_, bands_.size());
            n += e->count(x0, r0 - off, x1, r1 - off);
        } else {
            n += read(b)->count(x0, r0 - off, x1, r1 - off);
        }
    }
    return n;
}

void EdgeBands::release_below(int row) {
    std::lock_guard<std::mutex> lk(mu_);
    // Bands whose every row lies above `row`.
    bands_.erase(bands_.begin(), bands_.lower_bound(std::max(0, row) / rows_));
}

} // namespace rt
