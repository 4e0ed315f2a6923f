// instance_frame_test.cpp: what a hit inside instances and meshes carries for the patterns of
// the materials in there: the object's frame (composed through nesting, world again under a
// replacing modifier) and a mesh's (u,v).
#include "rtrace_core/instance.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

namespace {

const std::string kDir = std::string(QSR_TEST_DATA) + "/octrees/";

// The patterns' .cal file is found on RAYPATH, as stock finds it: the data folder, for one read.
rt::Scene scene_of(const std::string& records) {
    const char* old = std::getenv("RAYPATH");
    const std::string saved = old ? old : "";
    setenv("RAYPATH", kDir.c_str(), 1);
    try {
        rt::Scene s =
            rt::read_scene_text("void plastic grey 0 0 5 .5 .5 .5 0 0\n" + records, kDir + "t.rad");
        old ? setenv("RAYPATH", saved.c_str(), 1) : unsetenv("RAYPATH");
        return s;
    } catch (...) {
        old ? setenv("RAYPATH", saved.c_str(), 1) : unsetenv("RAYPATH");
        throw;
    }
}

} // namespace

TEST_CASE("mesh: (u,v) at a hit are the vertices' blended by its barycentric weights") {
    // uvgrid.obj: a 6x6 grid over the unit square, z = 0.15 ((x-.5)^2 + (y-.5)^2), u = 2x, v = y
    for (bool moved : {false, true}) {
        rt::Scene s = scene_of(moved ? "void mesh g 7 " + kDir + "uvgrid.rtm -s 2 -t 5 0 0\n0\n0\n"
                                     : "void mesh g 1 " + kDir + "uvgrid.rtm\n0\n0\n");
        rt::Bvh bvh;
        bvh.build(s);
        for (double x : {0.13, 0.5, 0.77})
            for (double y : {0.21, 0.64}) {
                rt::Vec3 o = moved ? rt::Vec3(5 + 2 * x, 2 * y, 3) : rt::Vec3(x, y, 3);
                rt::Hit h;
                REQUIRE(bvh.intersect(o, {0, 0, -1}, 0, -1, h));
                CHECK(rt::hit_material(s, h)->name == "uvmat");
                CHECK(h.u == Approx(2 * x).margin(2e-4)); // the OBJ has 4 decimals
                CHECK(h.v == Approx(y).margin(2e-4));
                REQUIRE(h.frame);
                REQUIRE(h.frame->scene->patterns);
                rt::Vec3 p = h.frame->xf.to_object.point(h.point); // the grid's own coordinates
                CHECK(p.x == Approx(x).margin(1e-6));
                CHECK(p.y == Approx(y).margin(1e-6));
            }
    }
}

TEST_CASE("instance: the frame of a hit inside nested instances, and none under a modifier") {
    // nest.oct holds objpat.oct -s 0.7 -rz 30; objpat's ball: centre (0 0 .5), radius .5
    rt::Scene s =
        scene_of("void instance n 9 " + kDir + "nest.oct -rz -50 -s 1.3 -t -1.5 2 0\n0\n0\n" +
                 "grey instance g 5 " + kDir + "objpat.oct -t 4 0 0\n0\n0\n");
    rt::Bvh bvh;
    bvh.build(s);
    rt::Hit h;
    REQUIRE(bvh.intersect({-1.5, 2, 5}, {0, 0, -1}, 0, -1, h));
    CHECK(h.t == Approx(5 - 0.91).epsilon(1e-6)); // the top: (0.5 + 0.5) * 0.7 * 1.3
    REQUIRE(h.frame);
    CHECK(rt::hit_material(s, h)->name == "chkmat");
    rt::Vec3 top = h.frame->xf.to_object.point(h.point);
    CHECK(top.x == Approx(0).margin(1e-6));
    CHECK(top.y == Approx(0).margin(1e-6));
    CHECK(top.z == Approx(1).margin(1e-6));
    CHECK(std::fabs(h.frame->xf.to_object.sca) == Approx(1 / 0.91));
    // off the axis: the point in objpat's frame is on its ball, and maps back to the world
    REQUIRE(bvh.intersect({-1.4, 2.15, 5}, {0, 0, -1}, 0, -1, h));
    REQUIRE(h.frame);
    rt::Vec3 p = h.frame->xf.to_object.point(h.point);
    CHECK(rt::length(p - rt::Vec3(0, 0, 0.5)) == Approx(0.5).epsilon(1e-6));
    rt::Vec3 back = h.frame->xf.to_world.point(p);
    CHECK(rt::length(back - h.point) < 1e-9);
    // a replacing modifier shades with the world's patterns
    REQUIRE(bvh.intersect({4, 0, 5}, {0, 0, -1}, 0, -1, h));
    CHECK(rt::hit_material(s, h)->name == "grey");
    CHECK(h.frame == nullptr);
}
