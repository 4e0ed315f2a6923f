// plan_picture_rows_test.cpp: the plan's pictures (-Eq, -Ep) written row by row as a plan is made
// from a guide read in bands (qsr::PlanPictureRows in qsr::PlanStream) are, byte for byte, the
// files write_plan_pictures writes from the plan made whole, in qsr's own formats and in those
// written through OpenImageIO (PNG, TIFF, EXR: their scanline writes).
#include "selective/plan_picture_rows.h"
#include "selective/plan_pictures.h"
#include "selective/plan_stream.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>

using qsr_test::constant_guide;
using qsr_test::temp_path;

namespace {

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

} // namespace

TEST_CASE("a plan's pictures written as it is made are those of the plan made whole",
          "[plan_pictures]") {
    struct Size {
        int w, h;
    };
    for (const Size& sz :
         {Size{37, 29}, Size{64, 64}, Size{33, 17}, Size{5, 1}, Size{1, 9}, Size{19, 70}})
        for (qsr::Mode mode : {qsr::Mode::Quadtree, qsr::Mode::Adaptive, qsr::Mode::Full})
            for (int max_leaf : {8, 16})
                for (const char* ext : {".pgm", ".pfm", ".hdr", ".png", ".tif", ".exr"}) {
                    INFO(sz.w << "x" << sz.h << " " << qsr::mode_name(mode) << " -Ex " << max_leaf
                              << " " << ext);
                    const rt::Guide g =
                        qsr_test::lined_guide(sz.w, sz.h, static_cast<uint32_t>(sz.w * 31 + sz.h));
                    qsr::SelectiveOptions o;
                    o.mode = mode;
                    o.qt.max_leaf = max_leaf;
                    o.quadtree_image = temp_path(std::string("whole_tree") + ext);
                    o.samples_image = temp_path(std::string("whole_samples") + ext);
                    qsr::write_plan_pictures(o, qsr::make_plan(g, o, 0.67, 3), "made whole");
                    qsr::SelectiveOptions s = o;
                    s.quadtree_image = temp_path(std::string("rows_tree") + ext);
                    s.samples_image = temp_path(std::string("rows_samples") + ext);
                    {
                        rt::GuideRows rows(g);
                        qsr::PlanPictureRows pictures(s, sz.w, sz.h, "made whole");
                        qsr::PlanStream stream(rows, s, 0.67, 3, rt::TileRect(), &pictures);
                    }
                    const std::string tree = bytes_of(s.quadtree_image),
                                      samples = bytes_of(s.samples_image);
                    REQUIRE(tree.size() > 10);
                    CHECK(qsr_test::without_dates(tree) == qsr_test::without_dates(bytes_of(o.quadtree_image)));
                    CHECK(qsr_test::without_dates(samples) == qsr_test::without_dates(bytes_of(o.samples_image)));
                    for (const std::string& f :
                         {o.quadtree_image, o.samples_image, s.quadtree_image, s.samples_image})
                        std::remove(f.c_str());
                }
}
