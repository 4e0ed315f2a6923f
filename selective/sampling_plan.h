// sampling_plan.h: which pixels a selective render traces: the paper's quadtree over a guide (one
// sample per leaf), srpict's 4x4 adaptive plan, and where in its leaf each sample lies.
#pragma once
#include "rtrace_core/frame.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rt {

// A guide (edge map, importance image) reduced to one value per pixel; row 0 is the top row, as
// in a picture file. Values are compared with a threshold: "an edge" is a value above it.
struct Guide {
    int width = 0, height = 0;
    std::vector<float> v; // width * height
    float at(int x, int row) const { return v[static_cast<size_t>(row) * width + x]; }
};

// Counts guide pixels above a threshold in any rectangle in constant time (a summed-area table).
class EdgeCount {
  public:
    EdgeCount(const Guide& g, double threshold);
    // Edge pixels in columns [x0, x1) and rows [r0, r1) (clipped to the guide).
    uint32_t count(int x0, int r0, int x1, int r1) const;
    bool any(int x0, int r0, int x1, int r1) const { return count(x0, r0, x1, r1) != 0; }
    uint64_t total() const { return count(0, 0, w_, h_); }

  private:
    int w_ = 0, h_ = 0;
    std::vector<uint32_t> sat_; // (w_+1) * (h_+1)
};

// A rectangle of pixels: columns [x, x+w), rows [row, row+h) counted from the top.
struct Leaf {
    int x = 0, row = 0, w = 0, h = 0;
    bool operator==(const Leaf& o) const { return x == o.x && row == o.row && w == o.w && h == o.h; }
};

struct QuadtreeOptions {
    double threshold = 0.1; // a node is split while it holds a guide value above this
    int min_leaf = 1;       // smallest leaf side (a power of two)
    int max_leaf = 8;       // largest leaf side (a power of two, >= min_leaf)
};

// Checks the options; returns an error text or "".
std::string check(const QuadtreeOptions& o);

// The leaves of the quadtree over the guide (section 4.2 of the paper): the picture is tiled with
// max_leaf squares (clipped at the right and bottom borders), and a node is split into its four
// quadrants while it holds an edge and is larger than min_leaf. Leaves come tile by tile (rows of
// tiles from the top), each tile depth first in the order top-left, top-right, bottom-left,
// bottom-right, so the order never depends on anything but the guide and the options.
std::vector<Leaf> quadtree_leaves(const Guide& g, const QuadtreeOptions& o);

// One ray to trace: it lands in picture pixel (x, row) (row from the top); (px, py) is the image
// point in pixel units with py counted from the bottom, as View::ray wants it (times 1/xres,
// 1/yres); seed is its random stream.
struct Sample {
    int x = 0, row = 0;
    double px = 0, py = 0;
    uint64_t seed = 0;
};

// The sample of a leaf: at its centre, or jittered within it by pj (rpict's -pj, a fraction of
// the leaf; clamped to [0, 1] so the sample never leaves its leaf). The seed is the pixel seed of
// the leaf's bottom-left pixel, and the jitter is drawn exactly as FrameRenderer::pixel() draws
// it, so a leaf of one pixel gives the same ray as pixel() and a guide that is all edges gives
// the same picture as -ps 1.
Sample leaf_sample(const Leaf& leaf, int height, double pj, uint64_t frame_seed);
// The sample of pixel (x, row) alone: the same ray as FrameRenderer::pixel(x, height - 1 - row).
inline Sample pixel_sample(int x, int row, int height, double pj, uint64_t frame_seed) {
    return leaf_sample(Leaf{x, row, 1, 1}, height, pj, frame_seed);
}

// srpict's adaptive plan (section 5 of the paper): a ray at the corners of every step x step block;
// where the guide shows no edge in the block (corners included) its other pixels are interpolated
// from the corners, else the block is split at its midpoints and each part treated the same way,
// down to one ray per pixel. Blocks share their corner rows and columns, as rpict's -ps grid
// does; the last column and row of the picture are always grid lines. (qsrpict -Em corners makes
// the same plan with larger blocks as it traces: rt::FrameOptions::split.)
struct AdaptivePlan {
    using Cell = GridCell; // corner pixels (closed range), rows from the top (frame.h)
    int width = 0, height = 0, step = 4;
    std::vector<uint8_t> traced; // width * height: 1 where a ray is traced
    std::vector<Cell> cells;     // the blocks that are interpolated, in plan order
    std::vector<int32_t> owner;  // per pixel: the cell that interpolates it, -1 where traced
    std::vector<int> grid_rows;  // the rows of the block grid, top down (last = height - 1)
    uint64_t traced_count = 0;

    // Bilinear weights of the corners (xa,ra) (xb,ra) (xa,rb) (xb,rb) for pixel (x, row) of cell c.
    void weights(const Cell& c, int x, int row, double w[4]) const;
    // Interpolates the untraced pixels of picture row `row` (into out, 3 floats per pixel) from
    // their cells' corners in rgb (the whole picture, 3 floats per pixel, row 0 at the top).
    void fill_row(int row, const float* rgb, float* out) const;
};

AdaptivePlan adaptive_plan(const Guide& g, double threshold, int step = 4);

} // namespace rt
