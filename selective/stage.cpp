// stage.cpp: the selective stage, step by step (see stage.h).
#include "selective/stage.h"

#include "rtrace_core/error.h"
#include "selective/refine.h"
#include "selective/sparse_ambient.h"

#include <string>
#include <utility>

namespace qsr {

Stage::Stage(const SelectiveOptions& o, int xres, int yres) : o_(o), guide_(rt::read_guide(o.guide)) {
    check_size(xres, yres);
    if (corners()) corners_ = std::make_unique<CornersFill>(guide_, o_);
}

Stage::Stage(const SelectiveOptions& o, rt::Guide guide, int xres, int yres) : o_(o), guide_(std::move(guide)) {
    check_size(xres, yres);
    if (corners()) corners_ = std::make_unique<CornersFill>(guide_, o_);
}

void Stage::check_size(int xres, int yres) const {
    if (guide_.width != xres || guide_.height != yres)
        throw rt::user_error(o_.guide_name() + ": guide is " + std::to_string(guide_.width) + "x" +
                             std::to_string(guide_.height) + ", picture is " + std::to_string(xres) + "x" +
                             std::to_string(yres));
}

void Stage::configure(rt::FrameOptions& fo) const {
    if (corners_) corners_->configure(fo);
}

void Stage::make_plan(rt::FrameRenderer& frame, double pj, uint64_t frame_seed) {
    pj_ = pj;
    seed_ = frame_seed;
    if (corners_) corners_->attach(frame);
    plan_ = qsr::make_plan(guide_, o_, pj, frame_seed);
    // A tile (-pr, -pT) traces the samples in it; the corners mode's frame keeps to the tile itself.
    if (!corners_ && !frame.region().empty()) crop_plan(plan_, frame.region());
}

bool Stage::anchored(const rt::RenderOptions& ro, bool traced_here) const {
    return traced_here && plan_.mode == Mode::Quadtree && o_.anchors > 0 && SparseAmbient::applies(ro);
}

void Stage::refine(const rt::FrameRenderer& frame, int threads, SampleHook* hook) {
    refine_plan(frame, plan_, o_.refine, o_.qt.min_leaf, pj_, seed_, threads, hook);
}

void Stage::render(rt::FrameRenderer& frame, int threads, int first_row, const Emit& emit,
                   const std::atomic<bool>* stop, SampleHook* hook) {
    if (corners_)
        frame.render(first_row, [&](int r, const float* rgb) { emit(r, rgb, nullptr); }, stop);
    else if (frame.region().empty())
        render_plan(frame, plan_, threads, first_row, emit, stop, &progress_, hook);
    else { // a tile: its rows, from its first column
        const rt::TileRect t = frame.region();
        auto emit_tile = [&](int r, const float* rgb, const uint8_t* sampled) {
            if (r < t.y0 || r >= t.y1) return;
            emit(r, rgb + 3 * static_cast<size_t>(t.x0), sampled ? sampled + t.x0 : nullptr);
        };
        render_plan(frame, plan_, threads, first_row, emit_tile, stop, &progress_, hook);
    }
}

double Stage::rows_done(const rt::FrameRenderer& frame) const {
    // Rows of what is written: the tile's, for a tile (the plan's rows run over the whole picture).
    const double rows = frame.region().empty() ? plan_.height : frame.region().height();
    return corners_ ? frame.progress() * rows : progress_.rows_done.load() * rows / plan_.height;
}

void Stage::finish(const rt::FrameRenderer& frame) {
    if (corners_) corners_->fill(plan_, frame);
}

} // namespace qsr
