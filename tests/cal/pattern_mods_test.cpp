// pattern_mods_test.cpp: pattern and texture records in scenes (brightfunc, colorfunc, brightdata,
// colordata, texfunc, texdata) as materials' modifiers: the colour and normal perturbation at a hit.
#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/scene.h"

#include "scene_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <unistd.h>

using namespace rt;
using qsr_test::material;
using qsr_test::read_error;

namespace {
PatternHit sky_ray(Vec3 d) {
    PatternHit h;
    h.dir = normalized(d);
    h.normal = -h.dir;
    h.rdot = 1;
    return h;
}
} // namespace

TEST_CASE("a gensky sky: brightfunc skybr over skybright.cal on a glow", "[cal][scene]") {
    Scene s = read_scene_text("void brightfunc skyfunc\n2 skybr skybright.cal\n0\n"
                              "7 1 1.090e+01 2.300e+01 6.505e-01 0.032292 -0.647833 0.761097\n"
                              "skyfunc glow skyglow 0 0 4 .9 .9 1.15 0\n"
                              "skyglow source sky 0 0 4 0 0 1 180\n",
                              "sky.rad");
    const Material& m = material(s, "skyglow");
    REQUIRE(m.pattern != nullptr);
    REQUIRE(s.patterns);
    // Stock rtrace's skybr for this sky (see cal_pattern_test.cpp), times the glow's colour.
    Color c = s.patterns->color(m.pattern, sky_ray({0.3, -0.5, 0.4}));
    CHECK(c.r == Approx(2.825276e+01).epsilon(2e-6));
    CHECK(c.b == Approx(2.825276e+01).epsilon(2e-6));
    CHECK(s.patterns->color(nullptr, sky_ray({0, 0, 1})).g == 1);
    CHECK(s.patterns->warning_count() == 0);
}

TEST_CASE("colorfunc chains multiply and data patterns interpolate", "[cal][scene]") {
    char tmpl[] = "/tmp/pattern_mods_testXXXXXX";
    REQUIRE(mkdtemp(tmpl));
    std::string dir = tmpl;
    std::ofstream(dir + "/ramp.dat") << "1\n0 1 3\n0 1 4\n";
    Scene s = read_scene_text("void colorfunc tint 4 A1 A2 Dz . 0 2 .5 2\n"
                              "tint brightfunc stripe 4 if(sin(PI*Px),1,.25) . -s 2 0 0\n"
                              "stripe plastic red 0 0 5 .5 .2 .1 0 0\n"
                              "void brightdata ramp 4 noop " +
                                  dir +
                                  "/ramp.dat . Px 0 0\n"
                                  "ramp glow lamp 0 0 4 1 1 1 0\n"
                                  "void colordata rgb 8 noop noop grey " +
                                  dir + "/ramp.dat " + dir + "/ramp.dat " + dir +
                                  "/ramp.dat . Py 0 0\n"
                                  "rgb glow lamp2 0 0 4 1 1 1 0\n",
                              "c.rad");
    PatternHit h;
    h.dir = Vec3(0, 0, 1);
    h.point = Vec3(1, 0.75, 0); // stripe: Px = 0.5 in the pattern's space (scaled by 2)
    Color c = s.patterns->color(material(s, "red").pattern, h);
    CHECK(c.r == Approx(0.5));
    CHECK(c.g == Approx(2));
    CHECK(c.b == Approx(1));
    h.point = Vec3(3, 0.75, 0); // Px = 1.5: sin < 0
    CHECK(s.patterns->color(material(s, "red").pattern, h).r == Approx(0.125));
    h.point = Vec3(0.75, 0.25, 0);
    CHECK(s.patterns->color(material(s, "lamp").pattern, h).g == Approx(2.5));
    // colordata: red and green through noop (own value), blue through grey of all three.
    Color d = s.patterns->color(material(s, "lamp2").pattern, h);
    CHECK(d.r == Approx(0.5));
    CHECK(d.g == Approx(0.5));
    CHECK(d.b == Approx(0.5 * (.265074126 + .670114631 + .064811243)));
    std::remove((dir + "/ramp.dat").c_str());
    rmdir(dir.c_str());
}

TEST_CASE("pattern errors name the record and the place in the expression or file",
          "[cal][scene]") {
    CHECK(read_error("void brightfunc p 2 nothere . 0 0\n") ==
          "t.rad:1: brightfunc \"p\": expression:1:1: undefined variable \"nothere\"");
    CHECK(read_error("void brightfunc p 1 x 0 0\n") ==
          "t.rad:1: brightfunc \"p\": too few string arguments");
    CHECK(read_error("void brightfunc p 2 x nofile.cal 0 0\n") ==
          "t.rad:1: brightfunc \"p\": cannot find function file \"nofile.cal\"");
    // A material modified by a pattern is stock's chain order (the surface's modifier first):
    // read; an antimatter cannot be.
    CHECK(read_error("void plastic m 0 0 5 1 1 1 0 0\nm brightfunc p 2 Px . 0 0\n") == "(no error)");
    CHECK(read_error("void plastic m 0 0 5 1 1 1 0 0\nvoid antimatter a 1 m 0 0\n"
                     "a brightfunc p 2 Px . 0 0\n") ==
          "t.rad:3: brightfunc \"p\": modifier \"a\" of a pattern is an antimatter");
    CHECK(read_error("void brightfunc p 3 Px . -rz 0 0\n") ==
          "t.rad:1: brightfunc \"p\": bad transform: -rz needs 1 number (degrees), found none");
    CHECK(read_error("void brightdata p 4 noop /nonexistent.dat . Px 0 0\n") ==
          "t.rad:1: brightdata \"p\": cannot find data file \"/nonexistent.dat\"");
    CHECK(read_error("void specfunc p 2 a . 0 0\nm plastic x 0 0 5 1 1 1 0 0\n") ==
          "t.rad:1: type \"specfunc\" (p) is not supported yet");
    // Textures on the refracting materials are read (tests/cli/cal_textures.sh renders them).
    CHECK(read_error("void texfunc p 4 0 0 Px . 0 0\np dielectric x 0 0 5 1 1 1 1.5 0\n") ==
          "(no error)");
}

TEST_CASE("texfunc perturbations: transformed to world space, summed along the chain", "[cal][scene]") {
    // -s 2 -rz 90: pattern x becomes world y, twice as long; stock divides by the scale again.
    Scene s = read_scene_text("void texfunc a 8 .2 0 0 . -s 2 -rz 90 0 0\n"
                              "a texfunc b 4 0 0 A1 . 0 1 .3\n"
                              "b colorfunc c 4 .5 1 1 . 0 0\n"
                              "c plastic m 0 0 5 1 1 1 0 0\n",
                              "t.rad");
    const Material& m = material(s, "m");
    REQUIRE(m.pattern != nullptr);
    CHECK(m.pattern->texture);
    Vec3 pert;
    Color c = s.patterns->color(m.pattern, sky_ray({0, 0, -1}), &pert);
    CHECK(pert.x == Approx(0).margin(1e-12));
    CHECK(pert.y == Approx(0.2));
    CHECK(pert.z == Approx(0.3));
    CHECK(c.r == Approx(0.5));
    CHECK(c.g == 1);
}

TEST_CASE("without a use for the perturbation (a light) textures are not evaluated", "[cal][scene]") {
    // The texture warns (log of a negative number) wherever it is evaluated.
    Scene s = read_scene_text("void colorfunc c 4 .5 1 1 . 0 0\n"
                              "c texfunc t 4 log(-1-Px*Px) 0 0 . 0 0\n"
                              "t brightfunc b 2 .25 . 0 0\n"
                              "b light m 0 0 3 1 1 1\n",
                              "t.rad");
    const Material& m = material(s, "m");
    REQUIRE(m.pattern != nullptr);
    Color c = s.patterns->color(m.pattern, sky_ray({0, 0, -1}));
    CHECK(c.r == Approx(0.125));
    CHECK(c.g == Approx(0.25));
    CHECK(s.patterns->warning_count() == 0);
    Vec3 pert;
    Color cp = s.patterns->color(m.pattern, sky_ray({0, 0, -1}), &pert);
    CHECK(cp.r == c.r);
    CHECK(cp.g == c.g);
    CHECK(s.patterns->warning_count() == 1); // log(): domain error, 0 used
    CHECK(pert.x == 0);
}

TEST_CASE("perturbed_normal: normalised, kept on the ray's side as stock's raynormal", "[cal]") {
    const Vec3 dir(0, 0, -1), ron(0, 0, 1);
    Vec3 pn;
    double d = perturbed_normal(ron, 1, Vec3(1, 0, 0), dir, pn);
    CHECK(pn.x == Approx(std::sqrt(0.5)));
    CHECK(d == Approx(std::sqrt(0.5)));
    // A perturbation that turns the normal away from the ray is mirrored back to its side.
    d = perturbed_normal(ron, 1, Vec3(0, 0, -2), dir, pn);
    CHECK(d == Approx(1));
    CHECK(pn.z == Approx(1));
    // A zero normal falls back to the surface's.
    d = perturbed_normal(ron, 1, Vec3(0, 0, -1), dir, pn);
    CHECK(d == 1);
    CHECK(pn.z == 1);
}
