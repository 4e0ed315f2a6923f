// predict_split.h: the prediction test of a split -ps cell (FrameOptions::predict, qsrpict -Eb):
// do the cell's new samples lie where bilinear interpolation of its corners puts them?
#pragma once
#include "rtrace_core/frame.h"

namespace rt {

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
