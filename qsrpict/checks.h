// checks.h: qsrpict's options checked against each other, against the scene files and against
// the outputs (never over an existing file) before any work; and the picture's size.
#pragma once
#include "qsrpict/options.h"

namespace qsrpict {

// Throws a user error (system error: a scene file that cannot be opened) for the first problem
// found; sets up the view (o.pic.view.setup()).
void check_options(Options& o);

// The picture's resolution and pixel aspect fitted to the view (rpict's normaspect).
struct PictureSize {
    int xres = 0, yres = 0;
    double pa = 0;
};
PictureSize picture_size(const Options& o);

// The tile to render (-pr, or -pT's tile of its grid, with edges on the renderer's chunks and
// bands) inside the picture of that size; empty without one. A user error where it is not inside
// the picture.
rt::TileRect tile_rect(const Options& o, const PictureSize& size);

} // namespace qsrpict
