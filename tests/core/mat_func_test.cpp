// mat_func_test.cpp: the function materials (plasfunc ... WGMDfunc): what they give in scenes with
// a known answer, their equivalences with plastic and metal, and one-line errors for bad records.
#include "render_helpers.h"
#include "rtrace_core/mat_func.h"

#include "scene_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

using namespace rt;
using qsr_test::read_error;
using qsr_test::center_radiance;

namespace {

// A folder with brdf.cal for the tests (names with a '/' are used as given).
struct CalDir {
    std::string dir;
    CalDir() {
        char tmpl[] = "/tmp/mat_func_testXXXXXX";
        REQUIRE(mkdtemp(tmpl));
        dir = tmpl;
        std::ofstream(dir + "/brdf.cal") << "three(dx,dy,dz,om) = 3;\n"
                                            "cosl(dx,dy,dz,om) = dz;\n"
                                            "half(v,dx,dy,dz,om) = v/2;\n"
                                            "ux = 1; uy = 0; uz = 0;\n";
        std::ofstream(dir + "/ramp.dat") << "1\n0 1 3\n0 1 4\n";
    }
    ~CalDir() {
        std::remove((dir + "/brdf.cal").c_str());
        std::remove((dir + "/ramp.dat").c_str());
        rmdir(dir.c_str());
    }
    std::string cal() const { return dir + "/brdf.cal"; }
};

// A floor at z = 0 seen straight down, lit by a distant source straight above (half-angle 5
// degrees), nothing else: the radiance is L * omega * (rdiff/pi + f * rspec) for a BRDF value f.
const char* const kSun = "void light sun 0 0 3 100 100 100\nsun source s 0 0 4 0 0 1 10\n";
const char* const kDown = "-vtv -vp 0 0 5 -vd 0 0 -1 -vu 0 1 0 -vh 10 -vv 10";
const double kOmega = 2 * kPi * (1 - std::cos(5 * kPi / 180));

std::string floor_with(const std::string& material) {
    return std::string(kSun) + material + "\nm polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";
}

} // namespace

TEST_CASE("plasfunc, metfunc and plasdata: diffuse plus the function times the specularity",
          "[mat_func]") {
    CalDir d;
    const double L = 100;
    Color p = center_radiance(
        read_scene_text(floor_with("void plasfunc m 2 three " + d.cal() + " 0 4 .5 .5 .5 .2"),
                        "t.rad"),
        kDown);
    // rdiff = (1 - .2) * .5; the function is 3 whatever the direction.
    CHECK(p.g == Approx(L * kOmega * (0.4 / kPi + 3 * 0.2)).epsilon(1e-4));
    // metfunc: the directional part also takes the material's colour.
    Color m = center_radiance(
        read_scene_text(floor_with("void metfunc m 2 three " + d.cal() + " 0 4 .5 .25 .5 .2"),
                        "t.rad"),
        kDown);
    CHECK(m.g == Approx(L * kOmega * (0.8 * 0.25 / kPi + 3 * 0.2 * 0.25)).epsilon(1e-4));
    // plasdata: the light's dz (1 here) looks up ramp.dat (0 -> 0 .. 1 -> 4), halved.
    Color dd = center_radiance(
        read_scene_text(floor_with("void plasdata m 4 half " + d.dir + "/ramp.dat " + d.cal() +
                                   " cosl 0 4 .5 .5 .5 .2"),
                        "t.rad"),
        kDown);
    CHECK(dd.r == Approx(L * kOmega * (0.4 / kPi + 2 * 0.2)).epsilon(1e-3));
}

TEST_CASE("transfunc lights the back through its directional transmission", "[mat_func]") {
    CalDir d;
    // Seen from below: the source shines through. trans = .5 (1 - .1), tspec = trans * .6.
    const std::string up = "-vtv -vp 0 0 -5 -vd 0 0 1 -vu 0 1 0 -vh 10 -vv 10";
    Color c = center_radiance(
        read_scene_text(floor_with("void transfunc m 2 three " + d.cal() + " 0 6 .5 .5 .5 .1 .5 .6"),
                        "t.rad"),
        up);
    const double trans = 0.5 * 0.9, tspec = trans * 0.6, tdiff = trans - tspec;
    CHECK(c.b == Approx(100 * kOmega * (0.5 * tdiff / kPi + 3 * 0.5 * tspec)).epsilon(1e-4));
}

TEST_CASE("plastic2 and metal2 with equal roughnesses are plastic and metal", "[mat_func]") {
    CalDir d;
    RenderOptions ro;
    ro.ss = 0; // the sampled ray along the mirror direction: no randomness
    const std::string view = "-vtv -vp 0 -4 3 -vd 0 .8 -.6 -vu 0 0 1 -vh 30 -vv 30";
    const std::string lamp = "void light l 0 0 3 50 50 50\nl sphere lamp 0 0 4 0 2 3 .3\n";
    auto render = [&](const std::string& m) {
        return qsr_test::render_text(lamp + m + "\nm sphere b 0 0 4 0 0 .5 .5\n", view, 24, 24,
                                     ro, 1);
    };
    for (auto [aniso, iso] :
         {std::pair<std::string, std::string>{"void plastic2 m 4 ux uy uz " + d.cal() +
                                                  " 0 6 .6 .4 .2 .05 .1 .1",
                                              "void plastic m 0 0 5 .6 .4 .2 .05 .1"},
          {"void metal2 m 4 0 0 1 . 0 6 .6 .4 .2 .8 .2 .2", "void metal m 0 0 5 .6 .4 .2 .8 .2"}}) {
        Picture a = render(aniso), b = render(iso);
        double worst = 0;
        for (size_t i = 0; i < a.rgb.size(); ++i)
            worst = std::max(worst, std::fabs(a.rgb[i] - b.rgb[i]) / (b.rgb[i] + 1e-3));
        INFO(aniso);
        CHECK(worst < 1e-3);
        CHECK(qsr_test::mean_of(a, 0) > 0.003); // the sphere is lit
    }
}

TEST_CASE("BRTDfunc: straight-through and mirror rays take the colour expressions", "[mat_func]") {
    CalDir d;
    const std::string glow = "void glow g 0 0 4 10 20 30 0\n"
                             "g polygon back 0 0 12 -9 -9 -3 9 -9 -3 9 9 -3 -9 9 -3\n";
    // Transmission .5 .25 .1 of the glow behind, nothing else.
    Color t = center_radiance(
        read_scene_text(glow + "void BRTDfunc m 10 0 0 0 .5 .25 .1 0 0 0 " + d.cal() +
                            " 0 9 0 0 0 0 0 0 0 0 0\nm polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
                        "t.rad"),
        kDown);
    CHECK(t.r == Approx(5).epsilon(1e-6));
    CHECK(t.g == Approx(5).epsilon(1e-6));
    CHECK(t.b == Approx(3).epsilon(1e-6));
    // Seen from below the glow is mirrored back: reflection .2, and Rdot < 0 picks the back.
    const std::string up = "-vtv -vp 0 0 -1 -vd 0 0 1 -vu 0 1 0 -vh 10 -vv 10";
    Color r = center_radiance(
        read_scene_text(glow + "void BRTDfunc m 10 if(-Rdot,.2,0) .2 .2 0 0 0 0 0 0 " + d.cal() +
                            " 0 9 0 0 0 0 0 0 0 0 0\nm polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
                        "t.rad"),
        up);
    CHECK(r.r == Approx(2).epsilon(1e-6));
    CHECK(r.b == Approx(6).epsilon(1e-6));
}

TEST_CASE("WGMDfunc: a pure view-through component and the diffuse parts", "[mat_func]") {
    const std::string glow = "void glow g 0 0 4 10 20 30 0\n"
                             "g polygon back 0 0 12 -9 -9 -3 9 -9 -3 9 9 -3 -9 9 -3\n";
    // ts = .4 with zero roughness: the glow behind at .4, untouched by Fresnel (rs is 0).
    Color t = center_radiance(
        read_scene_text(glow + "void WGMDfunc m 13 void 0 0 0 void .4 0 0 void 1 0 0 .\n0\n"
                               "9 0 0 0 0 0 0 0 0 0\n"
                               "m polygon f 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
                        "t.rad"),
        kDown);
    CHECK(t.g == Approx(8).epsilon(1e-6));
    // Diffuse reflection .5 under the sun from the front; from the back the back values (0).
    Color f = center_radiance(
        read_scene_text(floor_with("void WGMDfunc m 13 void 0 0 0 void 0 0 0 void 1 0 0 .\n0\n"
                                   "9 .5 .5 .5 .1 .1 .1 0 0 0"),
                        "t.rad"),
        kDown);
    CHECK(f.r == Approx(100 * kOmega * 0.5 / kPi).epsilon(1e-4));
}

TEST_CASE("function materials: one-line errors for bad records", "[mat_func]") {
    CalDir d;
    const std::string c = d.cal();
    struct Case {
        std::string text, msg;
    };
    const Case cases[] = {
        {"void plasfunc m 1 three 0 4 1 1 1 0",
         "t.rad:1: plasfunc \"m\": wrong number of string arguments (1, expected at least 2)"},
        {"void metfunc m 2 three " + c + " 0 3 1 1 1",
         "t.rad:1: metfunc \"m\": wrong number of real arguments (3, expected at least 4)"},
        {"void transfunc m 2 three " + c + " 0 5 1 1 1 0 0",
         "t.rad:1: transfunc \"m\": wrong number of real arguments (5, expected at least 6)"},
        {"void plasdata m 3 half x.dat " + c + " 0 4 1 1 1 0",
         "t.rad:1: plasdata \"m\": wrong number of string arguments (3, expected at least 4)"},
        {"void metdata m 4 half " + d.dir + "/ramp.dat " + c + " cosl 1 2 4 1 1 1 0",
         "t.rad:1: metdata \"m\": wrong number of integer arguments (1)"},
        {"void transdata m 5 half " + d.dir + "/ramp.dat " + c + " cosl cosl 0 6 1 1 1 0 0 0",
         "t.rad:1: transdata \"m\": data file \"" + d.dir +
             "/ramp.dat\" has 1 dimensions, the material gives 2 coordinates"},
        {"void BRTDfunc m 9 0 0 0 0 0 0 0 0 0 0 9 0 0 0 0 0 0 0 0 0",
         "t.rad:1: BRTDfunc \"m\": wrong number of string arguments (9, expected at least 10)"},
        {"void plastic2 m 4 ux uy uz " + c + " 0 5 1 1 1 0 .1",
         "t.rad:1: plastic2 \"m\": wrong number of real arguments (5, expected 6)"},
        {"void metal2 m 4 ux uy uz " + c + " 0 6 1 1 1 .5 0 .1",
         "t.rad:1: metal2 \"m\": roughness too small"},
        {"void trans2 m 4 ux uy uz " + c + " 0 6 1 1 1 0 .1 .1",
         "t.rad:1: trans2 \"m\": wrong number of real arguments (6, expected 8)"},
        {"void ashik2 m 4 ux uy uz " + c + " 0 9 1 1 1 0 0 0 1 1 1",
         "t.rad:1: ashik2 \"m\": wrong number of real arguments (9, expected 8)"},
        {"void WGMDfunc m 13 nomod 0 0 0 void 0 0 0 void 1 0 0 . 0 9 0 0 0 0 0 0 0 0 0",
         "t.rad:1: WGMDfunc \"m\": undefined modifier \"nomod\""},
        {"void plasfunc m 2 nofunc " + c + " 0 4 1 1 1 .1",
         "t.rad:1: plasfunc \"m\": expression:1:1: undefined function \"nofunc\""},
    };
    for (const Case& k : cases)
        CHECK(read_error(k.text) == k.msg);
    // A function or variable the file does not define, for every type.
    const std::string dat = d.dir + "/ramp.dat ";
    const std::pair<std::string, std::string> undefined[] = {
        {"void plasfunc m 2 nof " + c + " 0 4 1 1 1 .1", "function \"nof\""},
        {"void metfunc m 2 nof " + c + " 0 4 1 1 1 .1", "function \"nof\""},
        {"void transfunc m 2 nof " + c + " 0 6 1 1 1 .1 .5 .5", "function \"nof\""},
        {"void plasdata m 4 half " + dat + c + " nof 0 4 1 1 1 .1", "function \"nof\""},
        {"void metdata m 4 nof " + dat + c + " cosl 0 4 1 1 1 .1", "function \"nof\""},
        {"void transdata m 4 half " + dat + c + " nof 0 6 1 1 1 .1 .5 .5", "function \"nof\""},
        {"void BRTDfunc m 10 0 0 0 0 0 0 nof 0 0 " + c + " 0 9 0 0 0 0 0 0 0 0 0",
         "function \"nof\""},
        {"void BRTDfunc m 10 nof 0 0 0 0 0 0 0 0 " + c + " 0 9 0 0 0 0 0 0 0 0 0",
         "variable \"nof\""},
        {"void plastic2 m 4 nof uy uz " + c + " 0 6 1 1 1 .1 .1 .1", "variable \"nof\""},
        {"void metal2 m 4 ux nof uz " + c + " 0 6 1 1 1 .1 .1 .1", "variable \"nof\""},
        {"void trans2 m 4 ux uy nof " + c + " 0 8 1 1 1 .1 .1 .1 .5 .5", "variable \"nof\""},
        {"void ashik2 m 4 nof uy uz " + c + " 0 8 1 1 1 .1 .1 .1 10 10", "variable \"nof\""},
        {"void WGMDfunc m 13 void nof 0 0 void 0 0 0 void 1 0 0 . 0 9 0 0 0 0 0 0 0 0 0",
         "variable \"nof\""},
    };
    for (const auto& [text, what] : undefined) {
        const std::string type = text.substr(5, text.find(' ', 5) - 5);
        CHECK(read_error(text) == "t.rad:1: " + type + " \"m\": expression:1:1: undefined " + what);
    }
    CHECK(read_error("void plasfunc m 2 three nofile.cal 0 4 1 1 1 .1") ==
          "t.rad:1: plasfunc \"m\": cannot find function file \"nofile.cal\"");
}
