// predict_split.h: the prediction test of a split -ps cell (FrameOptions::predict, qsrpict -Eb):
// do the cell's new samples lie where bilinear interpolation of its corners puts them?
#pragma once
#include "rtrace_core/frame.h"

namespace rt {

// The bilinear interpolation of a cell's corners (c00 at column xa row ra, c10 at xb ra, c01 at
// xa rb, c11 at xb rb; closed ranges) at column x, row r: what the -ps plan writes there if the
// cell is not split.
inline void bilinear_at(const float* c00, const float* c10, const float* c01, const float* c11, int xa, int ra,
                        int xb, int rb, int x, int r, float* out) {
    const double u = xb > xa ? static_cast<double>(x - xa) / (xb - xa) : 0.0;
    const double v = rb > ra ? static_cast<double>(r - ra) / (rb - ra) : 0.0;
    for (int i = 0; i < 3; ++i)
        out[i] = static_cast<float>((1 - u) * (1 - v) * c00[i] + u * (1 - v) * c10[i] + (1 - u) * v * c01[i] +
                                    u * v * c11[i]);
}

// True where the sample s traced at (x, r) inside the cell differs from the corners' bilinear
// prediction there by more than md (bigdiff, as rpict's -pt compares neighbours): the cell holds
// more than a smooth gradient, and its sub-cells are to be tested again.
inline bool mispredicted(const float* c00, const float* c10, const float* c01, const float* c11, int xa, int ra,
                         int xb, int rb, int x, int r, const float* s, double md) {
    float p[3];
    bilinear_at(c00, c10, c01, c11, xa, ra, xb, rb, x, r, p);
    return bigdiff(s, p, md);
}

} // namespace rt
