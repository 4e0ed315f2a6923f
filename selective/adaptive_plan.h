// adaptive_plan.h: srpict's adaptive plan (paper section 5): rays at the corners of 4x4 blocks,
// the blocks the guide shows no edge in interpolated from their corners, the others split.
#pragma once
#include "rtrace_core/frame.h"
#include "selective/guide.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace rt {

// srpict's adaptive plan (section 5 of the paper): a ray at the corners of every step x step block;
// where the guide shows no edge in the block (corners included) its other pixels are interpolated
// from the corners, else the block is split at its midpoints and each part treated the same way,
// down to one ray per pixel. Blocks share their corner rows and columns, as rpict's -ps grid
// does; the last column and row of the picture are always grid lines. (qsrpict -Em corners makes
// the same plan with larger blocks as it traces: corners.h.)
struct AdaptivePlan {
    using Cell = GridCell; // corner pixels (closed range), rows from the top (frame.h)
    int width = 0, height = 0, step = 4;
    std::vector<uint8_t> traced; // width * height: 1 where a ray is traced
    std::vector<Cell> cells;     // the blocks that are interpolated, in plan order
    std::vector<int32_t> owner;  // per pixel: the cell that interpolates it, -1 where traced
    std::vector<int> grid_rows;  // the rows of the block grid, top down (last = height - 1)
    uint64_t traced_count = 0;

    // Bilinear weights of the corners (xa,ra) (xb,ra) (xa,rb) (xb,rb) for pixel (x, row) of cell c.
    static void weights(const Cell& c, int x, int row, double w[4]);
    // Pixel (x, row) of cell c from its corners in the cell's top and bottom rows (3 floats a
    // pixel, whole rows), into out (3 floats).
    static void interpolate(const Cell& c, int x, int row, const float* top, const float* bottom, float* out);
    // Interpolates the untraced pixels of picture row `row` (into out, 3 floats per pixel) from
    // their cells' corners in rgb (the whole picture, 3 floats per pixel, row 0 at the top).
    void fill_row(int row, const float* rgb, float* out) const;
    // The same with the rows at hand only: row_at(r) gives picture row r (3 floats per pixel).
    void fill_row(int row, const std::function<const float*(int)>& row_at, float* out) const;
};

AdaptivePlan adaptive_plan(const Guide& g, double threshold, int step = 4);

} // namespace rt
