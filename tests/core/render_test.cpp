// render_test.cpp: analytic scenes with known answers, stiff geometry, and determinism across
// threads.
#include "render_helpers.h"
#include "rtrace_core/picture_stats.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

using namespace qsr_test;

namespace {

std::string slurp(const std::string& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// Cornell box with every coordinate moved by t (the lexer keeps record structure intact).
std::string translated_cornell(double t) {
    std::string out;
    rt::LexOptions lo;
    rt::lex_scene_file(
        std::string(QSR_TEST_DATA) + "/reference/cornell/cornell.rad", lo, [&](rt::RawRecord&& r) {
            std::ostringstream o;
            o.precision(17);
            o << r.modifier << " " << r.type << " " << r.id << "\n0\n0\n" << r.rargs.size();
            for (size_t i = 0; i < r.rargs.size(); ++i)
                o << " " << (r.type == "polygon" ? r.rargs[i] + t : r.rargs[i]);
            out += o.str() + "\n";
        });
    return out;
}

} // namespace

TEST_CASE("Lambertian plane under a point-like source: E cos(theta) / r^2") {
    // Source: sphere of radius a and radiance L at height 1 above the origin; intensity L pi a^2.
    const double a = 0.002, L = 1000, rho = 0.5;
    std::string scene = "void light lamp 0 0 3 1000 1000 1000\nlamp sphere bulb 0 0 4 0 0 1 0.002\n"
                        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                        "grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n";
    rt::Scene s = rt::read_scene_text(scene, "lamb.rad");
    for (double x : {0.0, 0.5, 1.0, 2.0}) {
        std::ostringstream v;
        v << "-vtv -vp " << x << " 0.3 0.5 -vd 0 -0.6 -1 -vu 0 1 0 -vh 1 -vv 1";
        // The view ray through the centre hits the floor at (x, 0, 0).
        double r2 = x * x + 1, cost = 1 / std::sqrt(r2);
        double expect = rho / rt::kPi * (L * rt::kPi * a * a) * cost / r2;
        rt::Color c = center_radiance(s, v.str());
        CHECK(c.g == Approx(expect).epsilon(0.005));
    }
}

TEST_CASE("a white sphere lit from its centre has radiance L a^2 / R^2") {
    // Radiance's bubble faces inward; reflectance 1, source of radius a and radiance L at the
    // centre.
    std::string scene = "void light lamp 0 0 3 100 100 100\nlamp sphere bulb 0 0 4 0 0 0 0.01\n"
                        "void plastic white 0 0 5 1 1 1 0 0\nwhite bubble room 0 0 4 0 0 0 2\n";
    rt::Scene s = rt::read_scene_text(scene, "furnace.rad");
    rt::Color c = center_radiance(s, "-vtv -vp 0.5 0.5 0 -vd 0 0 1 -vu 0 1 0 -vh 10 -vv 10");
    CHECK(c.r == Approx(100 * 0.01 * 0.01 / 4).epsilon(1e-3));
}

TEST_CASE("closed furnace at -ab 0 returns reflectance times -av") {
    std::string scene = "void plastic w 0 0 5 .6 .7 .8 0 0\nw bubble room 0 0 4 0 0 0 3\n";
    rt::Scene s = rt::read_scene_text(scene, "furnace.rad");
    rt::RenderOptions ro;
    ro.av = rt::Color(1, 1, 1);
    rt::Picture p = render_scene(s, "-vta -vp 0 0 0 -vd 0 1 0 -vh 180 -vv 180", 16, 16, ro);
    // Every pixel inside the fisheye circle sees the wall: 0.6 0.7 0.8 exactly (RGBE aside).
    for (int y = 6; y < 10; ++y)
        for (int x = 6; x < 10; ++x) {
            CHECK(p.px(x, y)[0] == Approx(0.6).epsilon(1e-6));
            CHECK(p.px(x, y)[2] == Approx(0.8).epsilon(1e-6));
        }
}

TEST_CASE("mirror and glass conserve energy as their definitions say") {
    const std::string sky = "void glow sky 0 0 4 1 1 1 0\nsky source all 0 0 4 0 0 1 360\n";
    SECTION("mirror reflects its reflectance") {
        rt::Scene s = rt::read_scene_text(sky + "void mirror m 0 0 3 .8 .6 .4\n"
                                                "m polygon p 0 0 12 -1 2 -1 1 2 -1 1 2 1 -1 2 1\n",
                                          "m.rad");
        rt::Color c = center_radiance(s, "-vtv -vp 0 0 0 -vd 0 1 0 -vh 10 -vv 10");
        CHECK(c.r == Approx(0.8));
        CHECK(c.b == Approx(0.4));
    }
    SECTION("clear glass (transmissivity 1) passes everything: reflected + transmitted = 1") {
        rt::Scene s = rt::read_scene_text(sky + "void glass g 0 0 3 1 1 1\n"
                                                "g polygon p 0 0 12 -1 2 -1 1 2 -1 1 2 1 -1 2 1\n",
                                          "g.rad");
        rt::Color c = center_radiance(s, "-vtv -vp 0 0 0 -vd 0 1 0 -vh 10 -vv 10");
        CHECK(c.g == Approx(1.0).epsilon(1e-9));
    }
    SECTION("absorbing glass: T + R from Fresnel with multiple reflections at normal incidence") {
        rt::Scene s = rt::read_scene_text(sky + "void glass g 0 0 3 .9 .9 .9\n"
                                                "g polygon p 0 0 12 -1 2 -1 1 2 -1 1 2 1 -1 2 1\n",
                                          "g.rad");
        rt::Color c = center_radiance(s, "-vtv -vp 0 0 0 -vd 0 1 0 -vh 1 -vv 1");
        const double n = 1.52, t = 0.9, r = std::pow((n - 1) / (n + 1), 2);
        double T = (1 - r) * (1 - r) * t / (1 - r * r * t * t);
        double R = r * (1 + (1 - 2 * r) * t * t) / (1 - r * r * t * t);
        CHECK(c.g == Approx(T + R).epsilon(1e-4));
        CHECK(c.g < 1.0);
    }
}

TEST_CASE("stiff: the Cornell box moved by 1e5 and 1e6 renders as the untranslated one") {
    std::string view = "-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3";
    rt::Picture base = render_text(translated_cornell(0), view, 96, 96);
    for (double t : {1e5, 1e6}) {
        std::ostringstream v;
        v.precision(17);
        v << "-vtv -vp " << 278 + t << " " << 273 + t << " " << -800 + t
          << " -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3";
        rt::Picture moved = render_text(translated_cornell(t), v.str(), 96, 96);
        REQUIRE(all_finite_nonneg(moved));
        for (int c = 0; c < 3; ++c)
            CHECK(mean_of(moved, c) == Approx(mean_of(base, c)).epsilon(0.005));
        rt::RefComparison cmp = rt::compare_to_reference(base, moved);
        CHECK(cmp.rrms4 < 0.01); // no self-intersection speckles
    }
}

TEST_CASE("stiff: a sphere of radius 1e-4 covers its expected area") {
    std::string scene = "void glow g 0 0 4 1 1 1 0\ng sphere tiny 0 0 4 0 0 0 1e-4\n";
    // Seen from 1e-2 with a 2 degree view: the sphere's disk subtends asin(1e-2) in radius.
    rt::Picture p = render_text(scene, "-vtv -vp 0 -1e-2 0 -vd 0 1 0 -vh 2 -vv 2", 200, 200);
    REQUIRE(all_finite_nonneg(p));
    int lit = 0;
    for (size_t i = 0; i < p.rgb.size() / 3; ++i)
        lit += p.rgb[3 * i] > 0.5;
    double half = std::tan(1.0 * rt::kPi / 180); // image half-width on the plane at distance 1
    double rad = std::tan(std::asin(1e-2));      // disk radius at distance 1
    double expect = rt::kPi * rad * rad / (4 * half * half) * 200 * 200;
    CHECK(lit == Approx(expect).epsilon(0.03));
}

TEST_CASE("stiff: a polygon sliver under one degree") {
    // A 0.5 degree wedge of length 1 seen face on: area 0.5 * tan(0.5 deg).
    double w = std::tan(0.5 * rt::kPi / 180);
    std::ostringstream scene;
    scene << "void glow g 0 0 4 1 1 1 0\ng polygon sliver 0 0 9 0 0 0 1 0 " << -w / 2 << " 1 0 "
          << w / 2 << "\n";
    rt::Picture p = render_text(
        scene.str(), "-vtl -vp 0.5 -1 0 -vd 0 1 0 -vu 0 0 1 -vh 1.2 -vv 0.012", 2000, 2000);
    REQUIRE(all_finite_nonneg(p));
    int lit = 0;
    for (size_t i = 0; i < p.rgb.size() / 3; ++i)
        lit += p.rgb[3 * i] > 0.5;
    double pixel_area = (1.2 / p.width) * (0.012 / p.height);
    CHECK(lit * pixel_area == Approx(0.5 * w).epsilon(0.05));
}

TEST_CASE("stiff: surfaces 1e-4 apart show no speckles of the one behind") {
    std::string scene =
        "void light l 0 0 3 10 10 10\nl sphere lamp 0 0 4 0 0 5 0.5\n"
        "void plastic red 0 0 5 .8 .1 .1 0 0\nvoid plastic blue 0 0 5 .1 .1 .8 0 0\n"
        "blue polygon back 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n"
        "red polygon front 0 0 12 -1 -1 1e-4 1 -1 1e-4 1 1 1e-4 -1 1 1e-4\n";
    rt::Picture p = render_text(scene, "-vtv -vp 0 0 2 -vd 0 0 -1 -vu 0 1 0 -vh 40 -vv 40", 64, 64);
    REQUIRE(all_finite_nonneg(p));
    for (size_t i = 0; i < p.rgb.size() / 3; ++i) {
        CHECK(p.rgb[3 * i] >
              4 * p.rgb[3 * i + 2]); // red everywhere: never the blue plane, never black
        CHECK(p.rgb[3 * i] > 0.05);
    }
}

TEST_CASE("stiff: a source of radiance 1e6 beside one of 1e-2") {
    std::string scene =
        "void light big 0 0 3 1e6 1e6 1e6\nbig sphere hot 0 0 4 -2 0 1 0.001\n"
        "void light small 0 0 3 1e-2 1e-2 1e-2\nsmall sphere dim 0 0 4 2 0 1 0.3\n"
        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
        "grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n"
        "grey polygon wall 0 0 12 0 -5 0 0 5 0 0 5 3 0 -5 3\n"; // blocks the hot one from x > 0
    rt::Scene s = rt::read_scene_text(scene, "twosrc.rad");
    rt::Picture p = render_scene(s, "-vtv -vp 0 -6 4 -vd 0 1 -0.7 -vh 60 -vv 60", 64, 64);
    REQUIRE(all_finite_nonneg(p));
    // The floor under the dim source, shadowed from the bright one, is lit by the dim one alone.
    // The camera looks at (2, 0, 0): the dim source is straight above at height 1, radius 0.3.
    rt::Color c = center_radiance(s, "-vtv -vp 2 0.5 0.5 -vd 0 -1 -1 -vh 1 -vv 1");
    double expect = 0.5 / rt::kPi * 1e-2 * rt::kPi * 0.09 / 1.0;
    CHECK(c.g == Approx(expect).epsilon(0.02));
}

TEST_CASE("the picture is identical for every thread count and from run to run") {
    std::string text = slurp(std::string(QSR_TEST_DATA) + "/reference/cornell/cornell.rad");
    std::string view = "-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3";
    rt::Scene s = rt::read_scene_text(text, "cornell.rad");
    rt::Picture a = render_scene(s, view, 64, 64, {}, 1, 0.67, 1);
    rt::Picture b = render_scene(s, view, 64, 64, {}, 2, 0.67, 1);
    rt::Picture c = render_scene(s, view, 64, 64, {}, 3, 0.67, 1);
    rt::Picture d = render_scene(s, view, 64, 64, {}, 2, 0.67, 1);
    CHECK(a.rgb == b.rgb);
    CHECK(a.rgb == c.rgb);
    CHECK(b.rgb == d.rgb);
    rt::Picture e = render_scene(s, view, 64, 64, {}, 1, 0.67, 4);
    rt::Picture f = render_scene(s, view, 64, 64, {}, 2, 0.67, 4);
    CHECK(e.rgb == f.rgb);
}

TEST_CASE("view aspect fitting follows rpict's normaspect") {
    int x = 128, y = 128;
    double pa = 1;
    rt::View v = make_view("-vta -vh 66.67 -vv 37.5");
    rt::normaspect(v.aspect(), pa, x, y);
    CHECK(x == 128);
    CHECK(y == 72);
    x = y = 128;
    rt::View w = make_view("-vta -vh 180 -vv 175");
    rt::normaspect(w.aspect(), pa, x, y);
    CHECK(x == 128);
    CHECK(y == 124);
    rt::View bad;
    bad.horiz = 180;
    CHECK(bad.setup() == "illegal perspective view size");
}

TEST_CASE("virtual sources: -dr relays through one and two mirrors") {
    // A corner reflector: mirrors on the walls x = 0 (reflectance 0.5) and y = 0 (0.8), the sun
    // along (1,1,1). The floor point (1,2,0) sees the sun directly, through each mirror, and
    // through both: irradiance factors 1, +0.5 +0.8 (-dr 1), +0.5*0.8 (-dr 2).
    std::string scene = "void light sun 0 0 3 1e5 1e5 1e5\nsun source s 0 0 4 1 1 1 0.5\n"
                        "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                        "grey polygon floor 0 0 12 0 0 0 10 0 0 10 10 0 0 10 0\n"
                        "void mirror ma 0 0 3 .5 .5 .5\nvoid mirror mb 0 0 3 .8 .8 .8\n"
                        "ma polygon wall_x 0 0 12 0 0 0 0 10 0 0 10 10 0 0 10\n"
                        "mb polygon wall_y 0 0 12 0 0 0 0 0 10 10 0 10 10 0 0\n";
    rt::Scene s = rt::read_scene_text(scene, "corner.rad");
    std::string view = "-vtv -vp 1 2 0.5 -vd 0 0 -1 -vu 0 1 0 -vh 1 -vv 1";
    double v[3];
    for (int dr = 0; dr <= 2; ++dr) {
        rt::RenderOptions ro;
        ro.dr = dr;
        v[dr] = center_radiance(s, view, ro).g;
    }
    CHECK(v[1] / v[0] == Approx(2.3).epsilon(0.005));
    CHECK(v[2] / v[0] == Approx(2.7).epsilon(0.005));
}

TEST_CASE("-i gives irradiance at the first surface") {
    std::string scene = "void light lamp 0 0 3 1000 1000 1000\nlamp sphere bulb 0 0 4 0 0 1 0.002\n"
                        "void plastic grey 0 0 5 .2 .3 .4 0 0\n"
                        "grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n";
    rt::Scene s = rt::read_scene_text(scene, "irr.rad");
    rt::RenderOptions ro;
    ro.irradiance = true;
    rt::Color c = center_radiance(s, "-vtv -vp 1 0.3 0.5 -vd 0 -0.6 -1 -vu 0 1 0 -vh 1 -vv 1", ro);
    double r2 = 2, expect = 1000 * rt::kPi * 0.002 * 0.002 / std::sqrt(r2) / r2;
    CHECK(c.r == Approx(expect).epsilon(0.005));
    CHECK(c.b == Approx(expect).epsilon(0.005)); // the material's colour does not matter
}

TEST_CASE("every view type renders; fisheye corners are black") {
    rt::Scene s =
        rt::read_scene_text("void glow g 0 0 4 1 1 1 0\ng source all 0 0 4 0 0 1 360\n", "sky.rad");
    for (const char* v : {"-vtv -vh 60 -vv 60", "-vtl -vh 2 -vv 2", "-vtc -vh 360 -vv 90",
                          "-vth -vh 180 -vv 180", "-vta -vh 360 -vv 360", "-vts -vh 180 -vv 180"}) {
        INFO(v);
        rt::Picture p = render_scene(s, v, 32, 32);
        REQUIRE(all_finite_nonneg(p));
        CHECK(p.px(p.width / 2, p.height / 2)[0] == Approx(1));
        bool fisheye = std::string(v).find("-vth") == 0 || std::string(v).find("-vta") == 0;
        if (fisheye)
            CHECK(p.px(0, 0)[0] == 0);
        else
            CHECK(p.px(0, 0)[0] == Approx(1));
    }
}

TEST_CASE("polygon sources that are not quadrilaterals give their full light") {
    // A triangle against its integral, and a concave L-shaped hexagon against the same outline made
    // of two rectangles (quadrilaterals are sampled directly).
    auto floor_value = [](const std::string& lights, double ds) {
        rt::Scene s =
            rt::read_scene_text("void light l 0 0 3 10 10 10\n" + lights +
                                    "void plastic g 0 0 5 .5 .5 .5 0 0\n"
                                    "g polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
                                "tri.rad");
        rt::RenderOptions ro;
        ro.ds = ds;
        return center_radiance(s, "-vtv -vp 0.3 0.2 0.5 -vd 0 0 -1 -vu 0 1 0 -vh 1 -vv 1", ro).g;
    };
    // Triangle (0,0) (1,0) (0,1) at height 1 facing down: the irradiance below, integrated over a
    // fine grid of the triangle (both cosines 1/r at unit height), against the core's -ds 0.02.
    std::string tri = "l polygon t 0 0 9 0 0 1 0 1 1 1 0 1\n";
    double e = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n - i; ++j) {
            double x = (i + 0.5) / n, y = (j + 0.5) / n;
            if (x + y > 1) continue;
            double dx = x - 0.3, dy = y - 0.2, r2 = dx * dx + dy * dy + 1;
            e += 10.0 / (n * n) / (r2 * r2); // L dA cos_r cos_s / r^2 with both cosines 1/r
        }
    double expect = 0.5 / rt::kPi * e;
    CHECK(floor_value(tri, 0.02) == Approx(expect).epsilon(0.02));
    // L-shape (concave) = two rectangles.
    std::string ell = "l polygon L 0 0 18 0 0 1 0 1 1 0.5 1 1 0.5 0.5 1 1 0.5 1 1 0 1\n";
    std::string two = "l polygon a 0 0 12 0 0 1 0 1 1 0.5 1 1 0.5 0 1\nl polygon b 0 0 12 0.5 0 1 "
                      "0.5 0.5 1 1 0.5 1 1 0 1\n";
    CHECK(floor_value(ell, 0.02) == Approx(floor_value(two, 0.02)).epsilon(0.02));
}

namespace {

// A stack of 40 parallel trans panes 1 mm apart in front of the view, above a grey floor, lit by a
// sphere: `colour` is the panes' colour.
std::string pane_stack(const std::string& colour) {
    std::string s = "void trans pane_mat\n0\n0\n7 " + colour + " " + colour + " " + colour +
                    " 0.05 0 0.6 0.5\n"
                    "void light lamp 0 0 3 10 10 10\nlamp sphere bulb 0 0 4 0.5 0.5 3 0.2\n"
                    "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                    "grey polygon floor 0 0 12 -5 -5 -1 5 -5 -1 5 5 -1 -5 5 -1\n";
    for (int j = 0; j < 40; ++j) {
        std::string y = std::to_string(0.5 + j * 1e-3);
        s += "pane_mat polygon p" + std::to_string(j) + " 0 0 12 -1 " + y + " -1  1 " + y +
             " -1  1 " + y + " 1  -1 " + y + " 1\n";
    }
    return s;
}

// Rays traced for a 4x4 picture of scene text at -lr lr.
uint64_t rays_for(const std::string& text, int lr, bool& finite) {
    rt::Scene scene = rt::read_scene_text(text, "stack.rad");
    rt::RenderOptions ro;
    ro.lr = lr;
    rt::View v = make_view("-vtv -vp 0 -3 0 -vd 0 1 0 -vu 0 0 1 -vh 30 -vv 30");
    rt::Renderer ren(scene, ro);
    rt::FrameOptions fo;
    fo.xres = fo.yres = 4;
    fo.ps = 1;
    fo.pj = 0;
    fo.threads = 1;
    rt::FrameRenderer fr(ren, v, fo);
    finite = true;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            rt::Color c = fr.pixel(x, y);
            for (int k = 0; k < 3; ++k)
                if (!(c[k] >= 0 && std::isfinite(c[k]))) finite = false;
        }
    return ren.stats().rays.load();
}

} // namespace

TEST_CASE("the -lr limit bounds the ray tree of a non-physical trans colour (9.8)") {
    // Transmission does not count as a reflection and a coefficient above 1 keeps the ray's weight,
    // so without the bound every pane spawns a reflection and a transmission and the 16 pixels
    // took 43 million rays. Amplifying transmissions count toward -lr: the tree is 2^lr at most.
    bool finite = false;
    const uint64_t hot7 = rays_for(pane_stack("9.8"), 7, finite);
    CHECK(finite);
    CHECK(hot7 < 16 * 16 * (1 << 7)); // 2284 when written
    const uint64_t hot3 = rays_for(pane_stack("9.8"), 3, finite);
    CHECK(finite);
    CHECK(hot3 < hot7 / 4);
    const uint64_t hot1 = rays_for(pane_stack("9.8"), 1, finite);
    CHECK(hot1 < hot3);
    // A physical colour is ended by its weight (-lw), as before, and -lr 3 changes nothing.
    const uint64_t cool7 = rays_for(pane_stack("0.8"), 7, finite);
    CHECK(finite);
    CHECK(cool7 < 16 * 64);
    CHECK(rays_for(pane_stack("0.8"), 3, finite) == cool7);
}

TEST_CASE("a renderer made where an earlier one was does not take over its shadow cache") {
    // The same blocker in both scenes, opaque in the first and glass in the second; scenes and
    // renderers are made in the same storage, one after the other, and traced on one thread.
    auto scene_text = [](const char* blocker) {
        return std::string("void light lamp 0 0 3 1000 1000 1000\nlamp sphere bulb 0 0 4 0 0 1 0.01\n"
                           "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                           "void glass clear 0 0 3 .9 .9 .9\n"
                           "grey polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n") +
               blocker + " polygon lid 0 0 12 -.1 -.1 .5 .1 -.1 .5 .1 .1 .5 -.1 .1 .5\n";
    };
    const rt::View v = make_view("-vtv -vp 2 0 0.3 -vd -2 0 -0.3 -vu 0 0 1 -vh 1 -vv 1");
    rt::Vec3 org, dir;
    const double tmax = v.ray(0.5, 0.5, org, dir);
    std::optional<rt::Scene> scene;
    std::optional<rt::Renderer> ren;
    auto centre = [&](const char* blocker) {
        ren.reset();
        scene.emplace(rt::read_scene_text(scene_text(blocker), "cache.rad"));
        ren.emplace(*scene, rt::RenderOptions());
        rt::Rng rng(1);
        rt::Ray r = ren->primary(org, dir, tmax, &rng);
        ren->trace(r);
        return r.col.g;
    };
    CHECK(centre("grey") == 0);
    const double through_glass = centre("clear");
    CHECK(through_glass > 0);
    ren.reset();
    scene.reset();
}
