// shadow_test.cpp: a shadow ray that stops at the first opaque surface before its source
// (Ray::block_lim, Bvh::occluded_or_hit) gets the value that tracing it to its closest hit gives.
#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace qsr_test;

namespace {

// Many small opaque boxes, glass and trans panes, a second lamp and a mirror between a floor and
// the lamp, so shadow rays meet several surfaces on the way and the opaque one found first is
// often not the nearest.
std::string clutter_scene(const std::string& extra) {
    std::string s = "void light lamp 0 0 3 100 100 100\n"
                    "lamp polygon panel 0 0 12 -1 1 3  1 1 3  1 -1 3  -1 -1 3\n"
                    "void light lamp2 0 0 3 50 50 50\n"
                    "lamp2 sphere bulb 0 0 4 0.3 0.2 1.5 0.05\n"
                    "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                    "void metal steel 0 0 5 .6 .6 .6 .8 .05\n"
                    "void glass clear 0 0 3 .9 .9 .9\n"
                    "void trans veil 0 0 7 .7 .7 .7 0 0 .6 .5\n"
                    "void mirror silver 0 0 3 .8 .8 .8\n"
                    "grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n"
                    "clear polygon pane 0 0 12 -2 -2 1 2 -2 1 2 2 1 -2 2 1\n"
                    "veil polygon veilp 0 0 12 -2 -2 2 2 -2 2 2 2 2 -2 2 2\n"
                    "silver polygon mir 0 0 12 -.3 1.4 .5 .3 1.4 .5 .3 1.4 1.5 -.3 1.4 1.5\n";
    int n = 0;
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j) {
            const double x = 0.4 * i, y = 0.4 * j, z = 0.6 + 0.25 * ((i + j + 6) % 4);
            const char* mat = (i + j) % 2 ? "grey" : "steel";
            s += std::string(mat) + " sphere b" + std::to_string(n++) + " 0 0 4 " +
                 std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + " 0.09\n";
        }
    return s + extra;
}

// Traces shadow rays from points of the floor to points of the panel, with and without the
// early stop, and counts those whose values differ and those the lamp reached.
void compare(const rt::Scene& scene, int& differ, int& lit) {
    rt::RenderOptions ro;
    rt::Renderer ren(scene, ro);
    int floor = -1, panel = -1, src = -1;
    for (const rt::Surface& f : scene.surfaces) {
        if (f.name == "floor") floor = f.index;
        if (f.name == "panel") panel = f.index;
    }
    for (size_t i = 0; i < ren.sources().size(); ++i)
        if (ren.sources()[i].surf == panel) src = static_cast<int>(i);
    REQUIRE(floor >= 0);
    REQUIRE(src >= 0);
    rt::Rng rng(7);
    differ = lit = 0;
    for (int k = 0; k < 4000; ++k) {
        const rt::Vec3 p(4 * rng.next() - 2, 4 * rng.next() - 2, 0);
        const rt::Vec3 q(2 * rng.next() - 1, 2 * rng.next() - 1, 3);
        rt::Vec3 dir = q - p;
        const double dist = rt::normalize(dir);
        rt::Ray parent = ren.primary(p + rt::Vec3(0, 0, 1), rt::Vec3(0, 0, -1), 0, &rng);
        parent.t = 1;
        parent.hit.point = p;
        parent.hit.surf = floor;
        rt::Color col[2];
        for (int early = 0; early < 2; ++early) {
            rt::Ray sr;
            REQUIRE(ren.spawn(sr, parent, rt::kShadow, rt::Color(1, 1, 1)));
            sr.dir = dir;
            sr.src = src;
            sr.block_lim = early ? dist * (1 - 1e-9) : 0;
            ren.trace(sr);
            col[early] = sr.col;
        }
        if (col[0].r != col[1].r || col[0].g != col[1].g || col[0].b != col[1].b) ++differ;
        if (col[0].g > 0) ++lit;
    }
}

} // namespace

TEST_CASE("a shadow ray stopped at an opaque surface gets its traced value") {
    const rt::Scene scene = rt::read_scene_text(clutter_scene(""), "shadow.rad");
    int differ = 0, lit = 0;
    compare(scene, differ, lit);
    CHECK(differ == 0);
    CHECK(lit > 400);    // through the glass and the trans pane, between the balls
    CHECK(lit < 3600);   // and the balls block some
}

TEST_CASE("no early stop past where a shadow ray may turn") {
    // A dielectric slab turns the rays it meets: no stop once a ray may have met it. The slab
    // reaches far off to one side, so the traversal (nearer centre first) often finds a ball
    // before the slab: stopping there would be wrong (59 of these rays).
    const rt::Scene scene = rt::read_scene_text(
        clutter_scene("void dielectric water 0 0 5 .98 .98 .98 1.33 0\n"
                      "water polygon slab 0 0 12 -2 -2 .3 200 -2 .3 200 2 .3 -2 2 .3\n"),
        "shadow.rad");
    int differ = 0, lit = 0;
    compare(scene, differ, lit);
    CHECK(differ == 0);
    CHECK(lit > 0);
}
