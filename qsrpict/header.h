// header.h: the header of the picture qsrpict writes: rpict's lines (the command, SOFTWARE=,
// VIEW=, PIXASPECT=, CAPDATE=, GMT=, PRIMARIES=) and the selective plan's; a recovered picture
// keeps its own header and gets this command appended.
#pragma once
#include "qsrpict/options.h"
#include "rtrace_core/picture.h"
#include "selective/plan.h"

namespace qsrpict {

// `old`: the picture being recovered (with -r, -ro); `plan`: the selective plan (null: none);
// `anchored`: its samples share the ambient cache through anchors.
rt::PictureHeader picture_header(const Options& o, const rt::Picture& old, double pa, const qsr::Plan* plan,
                                 bool anchored);

} // namespace qsrpict
