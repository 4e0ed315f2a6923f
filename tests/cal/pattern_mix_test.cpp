// pattern_mix_test.cpp: the pattern mixtures (mixfunc, mixdata, mixpict, mixtext) as stock's
// raymixture() weighs two chains, and colorpict's picture coordinates (getpict()'s extents).
#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/scene.h"

#include "scene_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <tuple>
#include <unistd.h>

using namespace rt;
using qsr_test::material;

namespace {
PatternHit at(double x, double y) {
    PatternHit h;
    h.dir = Vec3(0, 0, -1);
    h.normal = Vec3(0, 0, 1);
    h.rdot = 1;
    h.point = Vec3(x, y, 0);
    return h;
}
// A pixel as stored in a Radiance picture and read back (RGBE: a zero channel beside a bright one
// reads as half a mantissa step, as in stock's colr_color()).
Color stored(float r, float g, float b) {
    const float in[3] = {r, g, b};
    std::uint8_t e[4];
    float out[3];
    rgb_to_rgbe(in, e);
    rgbe_to_rgb(e, out);
    return Color(out[0], out[1], out[2]);
}
struct TempDir {
    std::string path;
    TempDir() {
        char t[] = "/tmp/pattern_mix_testXXXXXX";
        REQUIRE(mkdtemp(t));
        path = t;
    }
    ~TempDir() {
        for (const char* f : {"/p.hdr", "/wide.hdr", "/a.fnt", "/r.dat"})
            std::remove((path + f).c_str());
        rmdir(path.c_str());
    }
};
} // namespace

TEST_CASE("mixfunc weighs its two chains by the bounded coefficient", "[cal][mix]") {
    Scene s = read_scene_text("void colorfunc f 4 1 .5 .25 . 0 0\n"
                              "void brightfunc b 2 2 . 0 0\n"
                              "void mixfunc m 4 f b Px . 0 0\n"
                              "void mixfunc v 4 void b Py . 0 0\n"
                              "m plastic pm 0 0 5 1 1 1 0 0\n"
                              "v plastic pv 0 0 5 1 1 1 0 0\n",
                              "m.rad");
    const PatternModifier* m = material(s, "pm").pattern;
    Color c = s.patterns->color(m, at(0.25, 0));
    CHECK(c.r == Approx(0.25 * 1 + 0.75 * 2));
    CHECK(c.g == Approx(0.25 * 0.5 + 0.75 * 2));
    CHECK(c.b == Approx(0.25 * 0.25 + 0.75 * 2));
    CHECK(s.patterns->color(m, at(3, 0)).g == Approx(0.5)); // bounded to 1: the fore chain
    CHECK(s.patterns->color(m, at(-1, 0)).g == Approx(2));  // bounded to 0: the back chain
    // void is no pattern: a factor of 1.
    CHECK(s.patterns->color(material(s, "pv").pattern, at(0, 0.5)).r == Approx(0.5 + 0.5 * 2));
}

TEST_CASE("a mixture of textures mixes their perturbations; a mixture's own modifier applies",
          "[cal][mix]") {
    Scene s = read_scene_text("void texfunc t 4 .4 0 0 . 0 0\n"
                              "void brightfunc half 2 .5 . 0 0\n"
                              "half mixfunc m 4 t void .25 . 0 0\n"
                              "m plastic p 0 0 5 1 1 1 0 0\n",
                              "t.rad");
    const PatternModifier* m = material(s, "p").pattern;
    CHECK(m->texture);
    Vec3 pert;
    Color c = s.patterns->color(m, at(0, 0), &pert);
    CHECK(pert.x == Approx(0.1));
    CHECK(c.r == Approx(0.5));
}

TEST_CASE("mixdata and mixtext choose by a data value and by the glyphs", "[cal][mix]") {
    TempDir d;
    std::ofstream(d.path + "/r.dat") << "1\n0 1 2\n0 1\n";
    std::ofstream(d.path + "/a.fnt") << "65 4 0 0 255 0 255 255 0 255\n"; // 'A' fills its cell
    Scene s = read_scene_text("void brightfunc two 2 2 . 0 0\n"
                              "void mixdata md 6 two void noop " +
                                  d.path +
                                  "/r.dat . Px 0 0\n"
                                  "void mixtext mt 5 void two " +
                                  d.path +
                                  "/a.fnt . A\n"
                                  "0\n9 0 1 0 1 0 0 0 -1 0\n"
                                  "md plastic p1 0 0 5 1 1 1 0 0\n"
                                  "mt plastic p2 0 0 5 1 1 1 0 0\n",
                              "t.rad");
    CHECK(s.patterns->color(material(s, "p1").pattern, at(0.75, 0)).r == Approx(0.75 * 2 + 0.25));
    const PatternModifier* t = material(s, "p2").pattern;
    CHECK(s.patterns->color(t, at(0.5, 0.5)).r == 1);  // on the glyph: void
    CHECK(s.patterns->color(t, at(1.5, 0.5)).r == 2);  // past it: the back pattern
    CHECK(s.patterns->color(t, at(0.5, -0.5)).r == 2); // below the line
}

TEST_CASE("colorpict: the shorter side spans 0..1, pixels at the grid's points", "[cal][mix]") {
    TempDir d;
    // 2x2: top row (1 0 0) (0 1 0), bottom row (0 0 1) (1 1 1).
    Picture p;
    p.width = p.height = 2;
    p.rgb = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    write_picture_file(d.path + "/p.hdr", p);
    Picture w; // 4x2: v spans 0..1, u 0..2
    w.width = 4, w.height = 2;
    w.rgb.assign(24, 0.5f);
    for (int k = 0; k < 3; ++k)
        w.px(3, 1)[k] = 1; // bottom right
    write_picture_file(d.path + "/wide.hdr", w);
    Scene s = read_scene_text("void colorpict c 7 red green blue " + d.path +
                                  "/p.hdr . Px Py 0 0\n"
                                  "void colorpict cw 7 red green blue " +
                                  d.path +
                                  "/wide.hdr . Px Py 0 0\n"
                                  "void mixpict mp 7 void c grey " +
                                  d.path +
                                  "/p.hdr . Px Py 0 0\n"
                                  "c plastic p 0 0 5 1 1 1 0 0\n"
                                  "cw plastic pw 0 0 5 1 1 1 0 0\n"
                                  "mp plastic pm 0 0 5 1 1 1 0 0\n",
                              "t.rad");
    const PatternModifier* c = material(s, "p").pattern;
    const Color red = stored(1, 0, 0), green = stored(0, 1, 0), blue = stored(0, 0, 1),
                white = stored(1, 1, 1), half = stored(.5f, .5f, .5f);
    Color bl = s.patterns->color(c, at(0, 0)), tr = s.patterns->color(c, at(1, 1));
    CHECK(bl.b == Approx(blue.b));
    CHECK(bl.r == Approx(blue.r));
    CHECK(tr.g == Approx(green.g));
    CHECK(tr.r == Approx(green.r));
    CHECK(s.patterns->color(c, at(0.5, 0.5)).r == Approx((red.r + green.r + blue.r + white.r) / 4));
    CHECK(s.patterns->color(material(s, "pw").pattern, at(2, 0)).r == Approx(white.r));
    CHECK(s.patterns->color(material(s, "pw").pattern, at(1, 0)).r == Approx(half.r));
    // mixpict: the coefficient is grey of the pixel; the fore side is void (a factor of 1), the
    // back side c (the same pixel).
    auto grey = [](const Color& p) {
        return .265074126 * p.r + .670114631 * p.g + .064811243 * p.b;
    };
    for (auto [x, y, px] : {std::tuple<double, double, Color>{1, 0, white}, {0, 1, red}}) {
        Color m = s.patterns->color(material(s, "pm").pattern, at(x, y));
        double k = std::min(1.0, grey(px)); // bounded to 0..1
        CHECK(m.r == Approx(k + (1 - k) * px.r));
        CHECK(m.g == Approx(k + (1 - k) * px.g));
    }
}
