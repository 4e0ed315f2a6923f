// stage.cpp: the selective stage, step by step (see stage.h).
#include "selective/stage.h"

#include "rtrace_core/error.h"
#include "selective/plan_pictures.h"
#include "selective/refine.h"
#include "selective/refine_bands.h"
#include "selective/sparse_ambient.h"

#include <string>
#include <utility>

namespace qsr {

Stage::Stage(const SelectiveOptions& o, int xres, int yres, bool whole) : o_(o) {
    if (whole_plan(whole)) {
        guide_ = rt::read_guide(o.guide);
        check_size(guide_.width, guide_.height, xres, yres);
    } else {
        rows_ = std::make_unique<rt::GuideRows>(o.guide);
        check_size(rows_->width(), rows_->height(), xres, yres);
        rows_->check(); // before the scene is read: a damaged guide stops the run at once
    }
    if (corners()) corners_ = std::make_unique<CornersFill>(*rows_, o_);
}

Stage::Stage(const SelectiveOptions& o, rt::Guide guide, int xres, int yres, bool whole) : o_(o) {
    check_size(guide.width, guide.height, xres, yres);
    if (whole_plan(whole))
        guide_ = std::move(guide);
    else
        rows_ = std::make_unique<rt::GuideRows>(std::move(guide));
    if (corners()) corners_ = std::make_unique<CornersFill>(*rows_, o_);
}

Stage::Stage(const SelectiveOptions& o, std::unique_ptr<rt::GuideRows> rows, int xres, int yres, bool whole)
    : o_(o) {
    check_size(rows->width(), rows->height(), xres, yres);
    if (whole_plan(whole)) {
        guide_ = rows->band(0, rows->height());
        guide_.nonfinite = rows->nonfinite();
    } else {
        rows_ = std::move(rows);
    }
    if (corners()) corners_ = std::make_unique<CornersFill>(*rows_, o_);
}

bool Stage::pictures() const { return !o_.quadtree_image.empty() || !o_.samples_image.empty(); }

bool Stage::whole_plan(bool whole) const {
    // The corners mode plans as it traces, whatever it is asked (its pictures drawn as it goes).
    return !corners() && whole;
}

void Stage::check_size(int w, int h, int xres, int yres) const {
    if (w != xres || h != yres)
        throw rt::user_error(o_.guide_name() + ": guide is " + std::to_string(w) + "x" + std::to_string(h) +
                             ", picture is " + std::to_string(xres) + "x" + std::to_string(yres));
}

void Stage::configure(rt::FrameOptions& fo) {
    if (corners_) corners_->configure(fo);
}

void Stage::make_plan(rt::FrameRenderer& frame, double pj, uint64_t frame_seed, const std::string& software) {
    pj_ = pj;
    seed_ = frame_seed;
    if (corners_) { // nothing to plan before: every row of the guide read, for its errors
        if (pictures()) {
            pictures_ = std::make_unique<PlanPictureRows>(o_, rows_->width(), rows_->height(), software);
            corners_->attach(frame, *pictures_);
        }
        rows_->scan();
        plan_ = Plan();
        plan_.mode = o_.mode;
        plan_.width = rows_->width(), plan_.height = rows_->height();
        return;
    }
    if (rows_) {
        std::unique_ptr<PlanPictureRows> pics;
        // -Ed's pictures are the refined plan's, drawn once it is refined (write_pictures).
        if (pictures() && !refines())
            pics = std::make_unique<PlanPictureRows>(o_, rows_->width(), rows_->height(), software);
        stream_ = std::make_unique<PlanStream>(*rows_, o_, pj, frame_seed, frame.region(), pics.get());
        plan_ = stream_->plan();
        return;
    }
    plan_ = qsr::make_plan(guide_, o_, pj, frame_seed);
    // A tile (-pr, -pT) traces the samples in it (the corners mode's frame keeps to the tile
    // itself).
    if (!frame.region().empty()) crop_plan(plan_, frame.region());
}

UnitSource& Stage::units() {
    if (stream_) return *stream_;
    if (!whole_units_) whole_units_ = std::make_unique<WholeUnits>(plan_);
    return *whole_units_;
}

void Stage::write_pictures(const std::string& software) {
    if (refined_) {
        if (pictures()) {
            PlanPictureRows pics(o_, plan_.width, plan_.height, software);
            refined_->draw(pics);
        }
        return;
    }
    if (!stream_ && !pictures_) write_plan_pictures(o_, plan_, software);
}

bool Stage::anchored(const rt::RenderOptions& ro, bool traced_here) const {
    return traced_here && plan_.mode == Mode::Quadtree && o_.anchors > 0 && SparseAmbient::applies(ro);
}

void Stage::share_ambient() {
    if (stream_) stream_->set_anchors(o_.anchors);
}

void Stage::refine(const rt::FrameRenderer& frame, int threads, SampleHook* hook) {
    if (!stream_) {
        refine_plan(frame, plan_, o_.refine, o_.qt.min_leaf, pj_, seed_, threads, hook);
        return;
    }
    refined_ = std::make_unique<RefinedBands>(frame, *stream_, *rows_, o_, pj_, seed_, threads, hook);
    plan_.samples = refined_->samples();
    plan_.refined_samples = refined_->refined_samples();
    plan_.refine_passes = refined_->passes();
}

void Stage::render(rt::FrameRenderer& frame, int threads, int first_row, const Emit& emit,
                   const std::atomic<bool>* stop, SampleHook* hook) {
    auto traced = [&](const Emit& e) {
        if (refined_)
            refined_->emit(first_row, e, stop, &progress_);
        else if (stream_)
            render_units(frame, *stream_, threads, first_row, e, stop, &progress_, hook);
        else
            render_plan(frame, plan_, threads, first_row, e, stop, &progress_, hook);
    };
    if (corners_)
        frame.render(first_row, [&](int r, const float* rgb) {
            emit(r, rgb, nullptr);
            corners_->written(r);
        }, stop);
    else if (frame.region().empty())
        traced(emit);
    else { // a tile: its rows, from its first column
        const rt::TileRect t = frame.region();
        auto emit_tile = [&](int r, const float* rgb, const uint8_t* sampled) {
            if (r < t.y0 || r >= t.y1) return;
            emit(r, rgb + 3 * static_cast<size_t>(t.x0), sampled ? sampled + t.x0 : nullptr);
        };
        traced(emit_tile);
    }
}

double Stage::rows_done(const rt::FrameRenderer& frame) const {
    // Rows of what is written: the tile's, for a tile (the plan's rows run over the whole picture).
    const double rows = frame.region().empty() ? plan_.height : frame.region().height();
    return corners_ ? frame.progress() * rows : progress_.rows_done.load() * rows / plan_.height;
}

void Stage::finish(const rt::FrameRenderer& frame) {
    if (corners_) corners_->fill(plan_, frame);
    if (pictures_) pictures_->commit();
}

} // namespace qsr
