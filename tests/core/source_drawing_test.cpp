// source_drawing_test.cpp: the image polygons' geometry, and small sources painted into pictures
// with the light they carry.
#include "render_helpers.h"
#include "rtrace_core/source_drawing.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace qsr_test;

TEST_CASE("source drawing: clipping, hull, area and least width of image polygons",
          "[source_drawing]") {
    const rt::ImagePolygon square = {{0.2, 0.2}, {0.6, 0.2}, {0.6, 0.6}, {0.2, 0.6}};
    CHECK(rt::polygon_area(square) == Approx(0.16));
    CHECK(rt::polygon_area(rt::clip_to_box(square, 0.4, 1, 0, 1)) == Approx(0.08));
    CHECK(rt::polygon_area(rt::clip_to_box(square, 0.5, 0.7, 0.5, 0.7)) == Approx(0.01));
    CHECK(rt::clip_to_box(square, 0.7, 1, 0, 1).empty());
    // A triangle clipped by a corner of the box becomes a quadrilateral of the right area.
    const rt::ImagePolygon tri = {{0, 0}, {1, 0}, {0, 1}};
    CHECK(rt::polygon_area(rt::clip_to_box(tri, 0, 0.5, 0, 1)) == Approx(0.375));
    // The hull of a square's corners and its centre is the square, counter-clockwise.
    rt::ImagePolygon pts = square;
    pts.push_back({0.4, 0.4});
    const rt::ImagePolygon h = rt::convex_hull(pts);
    REQUIRE(h.size() == 4);
    CHECK(rt::polygon_area(h) == Approx(0.16));
    // Least width: a 0.4 x 0.1 rectangle is 0.1 wide; with y doubled (aspect2 = 4) it is 0.2.
    const rt::ImagePolygon thin = {{0, 0}, {0.4, 0}, {0.4, 0.1}, {0, 0.1}};
    CHECK(rt::min_width2(thin, 1) == Approx(0.01));
    CHECK(rt::min_width2(thin, 4) == Approx(0.04));
}

namespace {

// A sun of 0.5 degrees and radiance L in front of a black sky, seen by a 20-degree view.
const double kL = 1e6;
std::string sun_scene(const std::string& extra = "") {
    return "void light solar 0 0 3 1e6 1e6 1e6\nsolar source sun 0 0 4 0.02 1 0.01 0.5\n" + extra;
}
const char* kView = "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 20 -vv 20";

// Sum of pixel values times each pixel's solid angle: the light the picture shows.
double picture_flux(const rt::Picture& p, const rt::View& v) {
    double s = 0;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            rt::Vec3 o, d;
            v.ray((x + 0.5) / p.width, (y + 0.5) / p.height, o, d);
            // A pixel of the image plane at distance 1 along the view, seen at cos^3.
            const double c = rt::dot(d, v.dir_unit);
            const double area = (2 * std::tan(10 * rt::kPi / 180) / p.width) *
                                (2 * std::tan(10 * rt::kPi / 180) / p.height);
            s += p.px(x, p.height - 1 - y)[1] * area * c * c * c;
        }
    return s;
}

} // namespace

TEST_CASE("source drawing: a sun smaller than a pixel shows with the light it carries",
          "[source_drawing]") {
    const rt::Scene s = rt::read_scene_text(sun_scene(), "sun.rad");
    const rt::View v = make_view(kView);
    const double half = 0.25 * rt::kPi / 180, omega = 2 * rt::kPi * (1 - std::cos(half));
    for (int ps : {1, 4}) {
        const rt::Picture p = render_scene(s, kView, 16, 16, {}, 2, 0, ps);
        CHECK(picture_flux(p, v) == Approx(kL * omega).epsilon(0.03));
        // One or a few pixels, none brighter than the sun and none at its full value: the pixel
        // centres all miss it.
        double hi = 0;
        for (float f : p.rgb)
            hi = std::max(hi, static_cast<double>(f));
        CHECK(hi > 0);
        CHECK(hi < 0.2 * kL);
    }
    // With -dv- sources are not seen at all.
    rt::RenderOptions ro;
    ro.dv = false;
    CHECK(mean_of(render_scene(s, kView, 16, 16, ro, 2, 0, 1), 1) == 0);
}

TEST_CASE("source drawing: a blocked sun, a large one, and the parallel view draw nothing extra",
          "[source_drawing]") {
    // A wall in front of the sun: its shadow ray is blocked, the picture shows only the wall.
    const rt::Scene blocked = rt::read_scene_text(
        sun_scene("void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                  "grey polygon wall 0 0 12 -5 3 -5 5 3 -5 5 3 5 -5 3 5\n"),
        "blocked.rad");
    const rt::Picture p = render_scene(blocked, kView, 16, 16, {}, 2, 0, 1);
    float hi = 0;
    for (float f : p.rgb)
        hi = std::max(hi, f);
    CHECK(hi < 1); // the wall is unlit (lit only from its back) and the sun hidden
    // A source wider than the sampling spacing is left to sampling.
    const auto one = [](int, int, int, int) { return 1; };
    const rt::Scene big = rt::read_scene_text(
        "void light solar 0 0 3 100 100 100\nsolar source sun 0 0 4 0 1 0 5\n", "big.rad");
    rt::Renderer ren(big, {});
    CHECK(rt::SourceDrawing(ren, make_view(kView), 16, 16, 0, one).size() == 0);
    const rt::Scene small = rt::read_scene_text(sun_scene(), "sun.rad");
    rt::Renderer ren2(small, {});
    CHECK(rt::SourceDrawing(ren2, make_view(kView), 16, 16, 0, one).size() == 1);
    CHECK(rt::SourceDrawing(ren2, make_view("-vtl -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 2 -vv 2"), 16,
                            16, 0, one)
              .size() == 0);
}
