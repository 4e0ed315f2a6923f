// adaptive_plan.cpp: srpict's 4x4 adaptive plan over a guide (paper section 5) and the
// interpolation of its blocks from their corners.
#include "selective/adaptive_plan.h"

#include "rtrace_core/error.h"
#include "selective/edge_count.h"

#include <functional>
#include <utility>

namespace rt {

void AdaptivePlan::weights(const Cell& c, int x, int row, double w[4]) {
    const double u = c.xb > c.xa ? static_cast<double>(x - c.xa) / (c.xb - c.xa) : 0.0;
    const double v = c.rb > c.ra ? static_cast<double>(row - c.ra) / (c.rb - c.ra) : 0.0;
    w[0] = (1 - u) * (1 - v);
    w[1] = u * (1 - v);
    w[2] = (1 - u) * v;
    w[3] = u * v;
}

void AdaptivePlan::fill_row(int row, const float* rgb, float* out) const {
    const size_t W = static_cast<size_t>(width);
    fill_row(row, [&](int r) { return rgb + 3 * static_cast<size_t>(r) * W; }, out);
}

void AdaptivePlan::interpolate(const Cell& c, int x, int row, const float* top, const float* bottom, float* out) {
    double w[4];
    weights(c, x, row, w);
    const float* c00 = &top[3 * static_cast<size_t>(c.xa)];
    const float* c10 = &top[3 * static_cast<size_t>(c.xb)];
    const float* c01 = &bottom[3 * static_cast<size_t>(c.xa)];
    const float* c11 = &bottom[3 * static_cast<size_t>(c.xb)];
    for (int i = 0; i < 3; ++i)
        out[i] = static_cast<float>(w[0] * c00[i] + w[1] * c10[i] + w[2] * c01[i] + w[3] * c11[i]);
}

void AdaptivePlan::fill_row(int row, const std::function<const float*(int)>& row_at, float* out) const {
    const int W = width;
    for (int x = 0; x < W; ++x) {
        const int32_t k = owner[static_cast<size_t>(row) * W + x];
        if (k < 0) continue;
        const Cell& c = cells[static_cast<size_t>(k)];
        interpolate(c, x, row, row_at(c.ra), row_at(c.rb), &out[3 * x]);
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
