// sampling_plan.cpp: the quadtree over a guide (paper section 4.2), srpict's 4x4 adaptive plan
// (paper section 5) and the position of each sample within its leaf.
#include "selective/sampling_plan.h"

#include "rtrace_core/error.h"
#include "rtrace_core/rng.h"

#include <algorithm>
#include <cmath>
#include <functional>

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

namespace {

bool power_of_two(int v) { return v > 0 && (v & (v - 1)) == 0; }

} // namespace

std::string check(const QuadtreeOptions& o) {
    if (!(o.threshold == o.threshold)) return "the guide threshold is not a number";
    if (!power_of_two(o.min_leaf))
        return "minimum leaf size " + std::to_string(o.min_leaf) + " is not a power of two";
    if (!power_of_two(o.max_leaf))
        return "maximum leaf size " + std::to_string(o.max_leaf) + " is not a power of two";
    if (o.max_leaf < o.min_leaf)
        return "maximum leaf size " + std::to_string(o.max_leaf) + " is smaller than the minimum " +
               std::to_string(o.min_leaf);
    if (o.max_leaf > 4096) return "maximum leaf size " + std::to_string(o.max_leaf) + " is over 4096";
    return "";
}

std::vector<Leaf> quadtree_leaves(const Guide& g, const QuadtreeOptions& o) {
    if (std::string err = check(o); !err.empty()) throw Error(ErrorKind::User, err);
    const int W = g.width, H = g.height;
    EdgeCount edges(g, o.threshold);
    std::vector<Leaf> leaves;
    // A node is the square of side s at (x, r), clipped to the picture.
    std::function<void(int, int, int)> node = [&](int x, int r, int s) {
        const int w = std::min(s, W - x), h = std::min(s, H - r);
        if (w <= 0 || h <= 0) return;
        if (s > o.min_leaf && edges.any(x, r, x + w, r + h)) {
            const int q = s / 2;
            node(x, r, q);
            node(x + q, r, q);
            node(x, r + q, q);
            node(x + q, r + q, q);
        } else {
            leaves.push_back(Leaf{x, r, w, h});
        }
    };
    for (int r = 0; r < H; r += o.max_leaf)
        for (int x = 0; x < W; x += o.max_leaf) node(x, r, o.max_leaf);
    return leaves;
}

Sample leaf_sample(const Leaf& leaf, int height, double pj, uint64_t frame_seed) {
    const int yb0 = height - (leaf.row + leaf.h); // the leaf's bottom pixel row, counted from the bottom
    Sample s;
    s.seed = pixel_seed(leaf.x, yb0, frame_seed);
    pj = std::min(1.0, std::max(0.0, pj));
    // The same draws as FrameRenderer::pixel() (rng.h).
    const Jitter j = pixel_jitter(s.seed, pj);
    const double jx = j.x, jy = j.y;
    // Written so that a one-pixel leaf computes x + 0.5 + jx exactly as pixel() does.
    s.px = (leaf.x + 0.5 * leaf.w) + leaf.w * jx;
    s.py = (yb0 + 0.5 * leaf.h) + leaf.h * jy;
    const int col = std::min(leaf.x + leaf.w - 1, std::max(leaf.x, static_cast<int>(std::floor(s.px))));
    const int yb = std::min(yb0 + leaf.h - 1, std::max(yb0, static_cast<int>(std::floor(s.py))));
    s.x = col;
    s.row = height - 1 - yb;
    return s;
}

void AdaptivePlan::weights(const Cell& c, int x, int row, double w[4]) const {
    const double u = c.xb > c.xa ? static_cast<double>(x - c.xa) / (c.xb - c.xa) : 0.0;
    const double v = c.rb > c.ra ? static_cast<double>(row - c.ra) / (c.rb - c.ra) : 0.0;
    w[0] = (1 - u) * (1 - v);
    w[1] = u * (1 - v);
    w[2] = (1 - u) * v;
    w[3] = u * v;
}

void AdaptivePlan::fill_row(int row, const float* rgb, float* out) const {
    const int W = width;
    for (int x = 0; x < W; ++x) {
        const int32_t k = owner[static_cast<size_t>(row) * W + x];
        if (k < 0) continue;
        const Cell& c = cells[static_cast<size_t>(k)];
        double w[4];
        weights(c, x, row, w);
        const float* c00 = &rgb[3 * (static_cast<size_t>(c.ra) * W + c.xa)];
        const float* c10 = &rgb[3 * (static_cast<size_t>(c.ra) * W + c.xb)];
        const float* c01 = &rgb[3 * (static_cast<size_t>(c.rb) * W + c.xa)];
        const float* c11 = &rgb[3 * (static_cast<size_t>(c.rb) * W + c.xb)];
        for (int i = 0; i < 3; ++i)
            out[3 * x + i] = static_cast<float>(w[0] * c00[i] + w[1] * c10[i] + w[2] * c01[i] + w[3] * c11[i]);
    }
}

AdaptivePlan adaptive_plan(const Guide& g, double threshold, int step) {
    if (step < 1) throw Error(ErrorKind::User, "adaptive block size " + std::to_string(step) + " is below 1");
    AdaptivePlan p;
    const int W = g.width, H = g.height;
    p.width = W, p.height = H, p.step = step;
    p.traced.assign(static_cast<size_t>(W) * H, 0);
    p.owner.assign(static_cast<size_t>(W) * H, -1);
    if (W <= 0 || H <= 0) return p;
    EdgeCount edges(g, threshold);
    auto grid = [step](int n) {
        std::vector<int> v;
        for (int i = 0; i < n; i += step) v.push_back(i);
        if (v.back() != n - 1) v.push_back(n - 1);
        return v;
    };
    const std::vector<int> cols = grid(W);
    p.grid_rows = grid(H);
    auto trace = [&](int x, int r) { p.traced[static_cast<size_t>(r) * W + x] = 1; };
    for (int r : p.grid_rows)
        for (int x : cols) trace(x, r);
    // The recursion of rpict's fillsample(), with the guide deciding instead of the samples.
    std::function<void(int, int, int, int)> fill = [&](int xa, int xb, int ra, int rb) {
        if (xb - xa <= 1 && rb - ra <= 1) return; // every pixel is a corner
        if (!edges.any(xa, ra, xb + 1, rb + 1)) {
            p.cells.push_back(AdaptivePlan::Cell{xa, ra, xb, rb});
            return;
        }
        const int xm = (xa + xb) / 2, rm = (ra + rb) / 2;
        if (xb - xa > 1 && rb - ra > 1) {
            trace(xm, ra), trace(xm, rb), trace(xa, rm), trace(xb, rm), trace(xm, rm);
            fill(xa, xm, ra, rm), fill(xm, xb, ra, rm), fill(xa, xm, rm, rb), fill(xm, xb, rm, rb);
        } else if (xb - xa > 1) {
            trace(xm, ra), trace(xm, rb);
            fill(xa, xm, ra, rb), fill(xm, xb, ra, rb);
        } else {
            trace(xa, rm), trace(xb, rm);
            fill(xa, xb, ra, rm), fill(xa, xb, rm, rb);
        }
    };
    auto pairs = [](const std::vector<int>& v) {
        std::vector<std::pair<int, int>> out;
        if (v.size() == 1) out.emplace_back(v[0], v[0]);
        for (size_t k = 0; k + 1 < v.size(); ++k) out.emplace_back(v[k], v[k + 1]);
        return out;
    };
    for (auto [ra, rb] : pairs(p.grid_rows))
        for (auto [xa, xb] : pairs(cols)) fill(xa, xb, ra, rb);
    // An untraced pixel belongs to the first cell, in plan order, that holds it.
    for (size_t k = 0; k < p.cells.size(); ++k) {
        const auto& c = p.cells[k];
        for (int r = c.ra; r <= c.rb; ++r)
            for (int x = c.xa; x <= c.xb; ++x) {
                const size_t i = static_cast<size_t>(r) * W + x;
                if (!p.traced[i] && p.owner[i] < 0) p.owner[i] = static_cast<int32_t>(k);
            }
    }
    for (uint8_t t : p.traced) p.traced_count += t;
    return p;
}

} // namespace rt
