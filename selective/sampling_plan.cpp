// sampling_plan.cpp: the quadtree over a guide (paper section 4.2) and the position of each sample
// within its leaf.
#include "selective/sampling_plan.h"

#include "rtrace_core/error.h"
#include "rtrace_core/rng.h"
#include "selective/edge_count.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace rt {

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

std::vector<Leaf> quadtree_leaves(const Guide& g, const QuadtreeOptions& o) { return quadtree_leaves(g, 0, g.height, o); }

std::vector<Leaf> quadtree_leaves(const Guide& band, int row0, int height, const QuadtreeOptions& o) {
    if (std::string err = check(o); !err.empty()) throw Error(ErrorKind::User, err);
    if (row0 % o.max_leaf != 0 || (row0 + band.height != height && band.height % o.max_leaf != 0))
        throw Error(ErrorKind::Internal, "a quadtree band that is not whole rows of tiles");
    const int W = band.width, H = row0 + band.height;
    EdgeCount edges(band, o.threshold);
    std::vector<Leaf> leaves;
    // A node is the square of side s at (x, r), clipped to the picture (rows of the picture; the
    // band's edge count is asked in its own rows).
    std::function<void(int, int, int)> node = [&](int x, int r, int s) {
        const int w = std::min(s, W - x), h = std::min(s, H - r);
        if (w <= 0 || h <= 0) return;
        if (s > o.min_leaf && edges.any(x, r - row0, x + w, r - row0 + h)) {
            const int q = s / 2;
            node(x, r, q);
            node(x + q, r, q);
            node(x, r + q, q);
            node(x + q, r + q, q);
        } else {
            leaves.push_back(Leaf{x, r, w, h});
        }
    };
    for (int r = row0; r < H; r += o.max_leaf)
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

} // namespace rt
