// octree_order_test.cpp: stock's voxel order read from an octree's tree, and the choices between
// coincident surfaces it makes, against stock rtrace's (-os) on the same rays.
#include "rtrace_core/geometry.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/octree_order.h"
#include "rtrace_core/scene.h"

#include "stock_hits.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace {

const std::string kOct = std::string(QSR_TEST_DATA) + "/octrees/";

using qsr_test::mismatches;
using qsr_test::stock_hits;

} // namespace

TEST_CASE("the octree's tree is kept, and walked in stock's voxel order") {
    rt::Scene scene = rt::read_scene({kOct + "twofaces.oct"}, {});
    REQUIRE(scene.octree);
    const rt::OctreeOrder& t = *scene.octree;
    CHECK_FALSE(t.empty());
    // Objects: grey 0, floor 1, square 2, the balls 3 to 10; every surface is in the tree.
    std::vector<int64_t> objs = t.objects();
    for (int64_t o = 1; o <= 10; ++o)
        CHECK(std::find(objs.begin(), objs.end(), o) != objs.end());
    CHECK(std::find(objs.begin(), objs.end(), 0) == objs.end());
    REQUIRE(scene.surfaces.size() == 10);
    CHECK(scene.surfaces[1].name == "square");
    CHECK(scene.surfaces[1].object == 2);
    // From straight above the square, its voxel holds both and the later object is tested first;
    // a ray grazing in from -x meets the floor in voxels the square is not in.
    CHECK(t.first_tested({1.55, 1.55, 5}, {0, 0, -1}, 1, 2) == 2);
    const rt::Vec3 graze = rt::normalized(rt::Vec3(1.55 + 6, 0, -0.5));
    CHECK(t.first_tested({-6, 1.55, 0.5}, graze, 1, 2) == 1);
    CHECK(t.first_tested({-6, 1.55, 0.5}, graze, 2, 7) == 2);       // only one of them on the way
    CHECK(t.first_tested({-6, 1.55, 0.5}, {-1, 0, 0}, 1, 2) == -1); // away from the cube
    CHECK(t.first_tested({9, 9, 9}, {0, 0, 1}, 1, 2) == -1);
}

TEST_CASE("between coincident faces of one material, the one stock's walk tests first") {
    // twofaces.oct: oconv -f twofaces.rad; the rays and names from stock rtrace -h -os.
    rt::Scene scene = rt::read_scene({kOct + "twofaces.oct"}, {});
    const auto rays = stock_hits(kOct + "twofaces_hits.txt");
    REQUIRE(rays.size() == 500);
    std::map<std::string, int> seen;
    CHECK(mismatches(scene, rays, &seen) == 0);
    CHECK(seen["floor"] > 100); // both outcomes are tested
    CHECK(seen["square"] > 100);
}

TEST_CASE("an instance's tie with a surface follows the walk, and inside it the front face wins") {
    // instances.oct: inst_d's plate lies on the floor and loses to it (the floor is tested first),
    // inst_a's wins (the instance is); inst_e's box face wins over its plate, facing the ray.
    rt::Scene scene = rt::read_scene({kOct + "instances.oct"}, {});
    REQUIRE(scene.octree);
    const auto rays = stock_hits(kOct + "instances_hits.txt");
    REQUIRE(rays.size() >= 30);
    std::map<std::string, int> seen;
    CHECK(mismatches(scene, rays, &seen) == 0);
    CHECK(seen["floor"] >= 10);
    CHECK(seen["plate"] >= 10);
    CHECK(seen["box.2310"] >= 10);
}

TEST_CASE("a tree deeper than any real one is a one-line error, not a deep recursion") {
    std::string d = "#?RADIANCE\noconv x.rad\nFORMAT=Radiance_octree\n\n";
    d += "\x01\x1c"; // magic number 284: one-byte object indices
    d += std::string{'0', '\0', '0', '\0', '0', '\0', '1', '\0'}; // the cube
    d += std::string(2, '\0');                                    // no scene files; no objects
    d += std::string(200, '\x02');                                // a tree 200 levels deep
    auto read = [&] { rt::read_octree_data(d, "deep.oct", {}, [](rt::RawRecord&&) {}); };
    REQUIRE_THROWS_WITH(read(), "deep.oct: damaged octree (more than 128 levels)");
}

TEST_CASE("ties that stock's rules decide alone, from an octree or from scene files") {
    // rules.oct: oconv -f rules.rad; glass under red, a face over its reversed twin, blue over an
    // earlier green, a later blue 5e-7 behind a green (it wins), two coincident spheres.
    const auto rays = stock_hits(kOct + "rules_hits.txt");
    REQUIRE(rays.size() == 80);
    for (const char* f : {"rules.oct", "rules.rad"}) {
        INFO(f);
        rt::Scene scene = rt::read_scene({kOct + f}, {});
        std::map<std::string, int> seen;
        CHECK(mismatches(scene, rays, &seen) == 0);
        CHECK(seen["d_far"] == 16);
        CHECK(seen["b_front"] == 16);
    }
}
