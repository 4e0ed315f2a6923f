// sampling_plan.h: which pixels a selective render traces: the paper's quadtree over a guide (one
// sample per leaf), and where in its leaf each sample lies. (srpict's 4x4 plan: adaptive_plan.h.)
#pragma once
#include "selective/guide.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rt {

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
// The same for the rows of tiles in a band of the picture: `band` holds picture rows row0 ..
// row0 + band.height - 1 of a picture `height` rows tall, row0 is a multiple of max_leaf and the
// band ends on a tile row or at the bottom; the leaves (rows counted in the picture) are those
// quadtree_leaves gives for these tiles, in its order (the tiles are independent).
std::vector<Leaf> quadtree_leaves(const Guide& band, int row0, int height, const QuadtreeOptions& o);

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

} // namespace rt
