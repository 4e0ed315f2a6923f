// octree_order_test.cpp: stock's voxel order read from an octree's tree, and the choices between
// coincident surfaces it makes, against stock rtrace's (-os) on the same rays.
#include "rtrace_core/geometry.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/octree_order.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace {

const std::string kOct = std::string(QSR_TEST_DATA) + "/octrees/";

struct StockHit {
    rt::Vec3 org, dir;
    std::string name;
};

// Rays and the surface stock's rtrace -os named for each (x y z dx dy dz name per line).
std::vector<StockHit> stock_hits(const std::string& file) {
    std::ifstream in(kOct + file);
    std::vector<StockHit> out;
    StockHit h;
    while (in >> h.org.x >> h.org.y >> h.org.z >> h.dir.x >> h.dir.y >> h.dir.z >> h.name)
        out.push_back(h);
    return out;
}

// The name rtrace -os prints for a hit: the surface's; inside an instance with a modifier of its
// own, the instance's; inside a void one, the surface's in the instanced octree.
std::string hit_name(const rt::Scene& scene, const rt::Hit& h, const rt::Vec3& org,
                     const rt::Vec3& dir) {
    if (h.surf < 0) return "*";
    const int ns = static_cast<int>(scene.surfaces.size());
    if (h.surf < ns) return scene.surfaces[static_cast<size_t>(h.surf)].name;
    const rt::Instance& in = *scene.instances[static_cast<size_t>(h.surf - ns)];
    if (in.mod) return in.name;
    const rt::Vec3 o = in.inv.point(org), d = in.inv.vector(dir) * in.scale;
    rt::Hit ih;
    if (!in.obj->bvh.intersect(o, d, 0.0, 0.0, -1, ih) || ih.surf < 0) return "?";
    return hit_name(in.obj->scene, ih, o, d);
}

int mismatches(const rt::Scene& scene, const std::vector<StockHit>& rays,
               std::map<std::string, int>& seen) {
    rt::Bvh bvh;
    bvh.build(scene);
    int bad = 0;
    for (const StockHit& r : rays) {
        rt::Hit h;
        bvh.intersect(r.org, r.dir, 0.0, -1, h);
        const std::string got = hit_name(scene, h, r.org, r.dir);
        ++seen[r.name];
        if (got != r.name) {
            ++bad;
            UNSCOPED_INFO("ray " << r.org.x << " " << r.org.y << " " << r.org.z << " " << r.dir.x
                                 << " " << r.dir.y << " " << r.dir.z << ": stock " << r.name
                                 << ", here " << got);
        }
    }
    return bad;
}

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
    const auto rays = stock_hits("twofaces_hits.txt");
    REQUIRE(rays.size() == 500);
    std::map<std::string, int> seen;
    CHECK(mismatches(scene, rays, seen) == 0);
    CHECK(seen["floor"] > 100); // both outcomes are tested
    CHECK(seen["square"] > 100);
}

TEST_CASE("an instance's tie with a surface follows the walk, and inside it the front face wins") {
    // instances.oct: inst_d's plate lies on the floor and loses to it (the floor is tested first),
    // inst_a's wins (the instance is); inst_e's box face wins over its plate, facing the ray.
    rt::Scene scene = rt::read_scene({kOct + "instances.oct"}, {});
    REQUIRE(scene.octree);
    const auto rays = stock_hits("instances_hits.txt");
    REQUIRE(rays.size() >= 30);
    std::map<std::string, int> seen;
    CHECK(mismatches(scene, rays, seen) == 0);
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
    const auto rays = stock_hits("rules_hits.txt");
    REQUIRE(rays.size() == 80);
    for (const char* f : {"rules.oct", "rules.rad"}) {
        INFO(f);
        rt::Scene scene = rt::read_scene({kOct + f}, {});
        std::map<std::string, int> seen;
        CHECK(mismatches(scene, rays, seen) == 0);
        CHECK(seen["d_far"] == 16);
        CHECK(seen["b_front"] == 16);
    }
}
