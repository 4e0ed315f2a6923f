// stage_test.cpp: the selective stage as a front end runs it: the guide checked against the
// picture, the plan traced, and the corners mode's plan filled in from what it traced.
#include "render_setup.h"
#include "rtrace_core/error.h"
#include "selective/stage.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>

using qsr_test::constant_guide;
using qsr_test::temp_path;

namespace {

// A guide file: all quiet but an edge along column 10.
std::string guide_file(const std::string& name, int w, int h) {
    rt::Guide g = constant_guide(w, h, 0);
    for (int r = 0; r < h; ++r) g.v[static_cast<size_t>(r) * w + 10] = 1;
    const std::string path = temp_path(name);
    std::remove(path.c_str());
    rt::write_image_file(path, w, h, 1, g.v, "stage_test");
    return path;
}

} // namespace

TEST_CASE("the guide must have the picture's size", "[stage]") {
    qsr::SelectiveOptions o;
    o.guide = guide_file("size.pgm", 24, 16);
    REQUIRE_NOTHROW(qsr::Stage(o, 24, 16));
    try {
        qsr::Stage(o, 25, 16);
        FAIL("no error");
    } catch (const rt::Error& e) {
        REQUIRE(e.kind() == rt::ErrorKind::User);
        REQUIRE(std::string(e.what()) == o.guide + ": guide is 24x16, picture is 25x16");
    }
    std::remove(o.guide.c_str());
}

TEST_CASE("the stage traces its plan row by row, as render_plan does", "[stage]") {
    qsr::SelectiveOptions o;
    o.guide = guide_file("plan.pgm", 32, 16);
    qsr_test::Setup s(32, 16);
    qsr::Stage stage(o, 32, 16);
    REQUIRE_FALSE(stage.corners());
    stage.configure(s.fo); // nothing to change outside the corners mode
    REQUIRE(s.fo.ps == 4);
    stage.make_plan(*s.frame, 0.67, 0);
    REQUIRE(stage.plan().samples > 8); // the edge's leaves are small
    REQUIRE(stage.anchored(rt::RenderOptions(), true) == false); // -ab 0: no cache to share
    int rows = 0;
    uint64_t sampled = 0;
    stage.render(*s.frame, 2, 0, [&](int r, const float*, const uint8_t* m) {
        REQUIRE(r == rows++);
        sampled += static_cast<uint64_t>(std::count(m, m + 32, 1));
    }, nullptr, nullptr);
    REQUIRE(rows == 16);
    REQUIRE(stage.rows_done(*s.frame) == 16);
    REQUIRE(sampled == stage.plan().samples);
    std::remove(o.guide.c_str());
}

TEST_CASE("the corners mode: rpict's -ps plan split where the guide has edges", "[stage]") {
    qsr::SelectiveOptions o;
    o.guide = guide_file("corners.pgm", 33, 17);
    o.mode = qsr::Mode::Corners;
    o.samples_image = qsr_test::temp_path("corners_samples.png"); // written through OpenImageIO, band by band
    qsr_test::Setup s(33, 17);
    qsr::Stage stage(o, 33, 17);
    REQUIRE(stage.corners());
    REQUIRE_FALSE(stage.refines());
    stage.configure(s.fo);
    REQUIRE(s.fo.ps == 8);         // -Ex: the grid
    REQUIRE_FALSE(s.fo.contrast);  // no -Ed: the guide alone splits
    REQUIRE_FALSE(s.fo.split(0, 0, 8, 8)); // columns 0..8: no edge
    REQUIRE(s.fo.split(8, 0, 16, 8));      // holds column 10
    REQUIRE_FALSE(s.fo.split(16, 0, 24, 8));
    qsr_test::Setup t(33, 17);
    t.fo = s.fo;
    rt::FrameRenderer frame(*t.ren, t.view, t.fo);
    stage.make_plan(frame, 0.67, 0);
    int rows = 0;
    stage.render(frame, 2, 0, [&](int r, const float*, const uint8_t* m) {
        REQUIRE(m == nullptr); // a full picture
        REQUIRE(r == rows++);
    }, nullptr, nullptr);
    REQUIRE(rows == 17);
    stage.finish(frame);
    const qsr::Plan& p = stage.plan();
    REQUIRE(p.samples == frame.pixels_traced());
    REQUIRE(p.sampled.empty()); // the picture written as the rows were, nothing kept
    std::vector<uint8_t> sampled;
    for (float v : rt::read_guide(o.samples_image).v) sampled.push_back(v > 0.5f);
    std::remove(o.samples_image.c_str());
    REQUIRE(sampled.size() == 33u * 17u);
    REQUIRE(static_cast<uint64_t>(std::count(sampled.begin(), sampled.end(), 1)) == p.samples);
    // Every pixel of the edge column is traced; a quiet cell is interpolated from its corners.
    for (int r = 0; r < 17; ++r) REQUIRE(sampled[static_cast<size_t>(r) * 33 + 10] == 1);
    REQUIRE(sampled[static_cast<size_t>(4) * 33 + 20] == 0);
    // A plan picture qsr writes itself is written as the rows are (plan_picture_rows.h), the
    // same flags, and none is kept.
    o.samples_image = qsr_test::temp_path("corners_samples.pgm");
    {
        qsr::Stage rows_stage(o, 33, 17);
        qsr_test::Setup v(33, 17);
        rows_stage.configure(v.fo);
        rt::FrameRenderer rows_frame(*v.ren, v.view, v.fo);
        rows_stage.make_plan(rows_frame, 0.67, 0, "test");
        rows_stage.render(rows_frame, 2, 0, [](int, const float*, const uint8_t*) {}, nullptr, nullptr);
        rows_stage.finish(rows_frame);
        REQUIRE(rows_stage.plan().samples == p.samples);
        REQUIRE(rows_stage.plan().sampled.empty());
        const rt::Guide written = rt::read_guide(o.samples_image);
        REQUIRE(written.v.size() == sampled.size());
        for (size_t i = 0; i < sampled.size(); ++i) REQUIRE(written.v[i] == static_cast<float>(sampled[i]));
        std::remove(o.samples_image.c_str());
    }
    // Without plan pictures only the count is kept (no flag per pixel of the picture), and the
    // guide is held a few bands at a time.
    o.samples_image.clear();
    qsr::Stage lean(o, 33, 17);
    qsr_test::Setup u(33, 17);
    lean.configure(u.fo);
    rt::FrameRenderer lean_frame(*u.ren, u.view, u.fo);
    lean.make_plan(lean_frame, 0.67, 0);
    lean.render(lean_frame, 2, 0, [](int, const float*, const uint8_t*) {}, nullptr, nullptr);
    lean.finish(lean_frame);
    REQUIRE(lean.plan().samples == p.samples);
    REQUIRE(lean.plan().sampled.empty());
    REQUIRE(lean.plan().adaptive.cells.empty());
    std::remove(o.guide.c_str());
}
