// oconv_tree_test.cpp: the tree built for scene files against the one stock oconv wrote for
// them, node by node, and the ties it then decides against stock rtrace's (-os) on the same rays.
#include "rtrace_core/geometry.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/oconv_tree.h"
#include "rtrace_core/octree_order.h"
#include "rtrace_core/scene.h"

#include "stock_hits.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <unistd.h>

namespace {

const std::string kOct = std::string(QSR_TEST_DATA) + "/octrees/";

rt::SceneReadOptions options() {
    rt::SceneReadOptions so;
    so.tools_dir = std::string(QSR_BUILD_DIR) + "/bin"; // objects.rad runs genbox and xform
    return so;
}

// The first place two trees differ, as the path of child indices from the root ("" if none).
std::string first_difference(const rt::OctreeOrder& a, const rt::OctreeOrder& b, int32_t na,
                             int32_t nb, const std::string& path) {
    const int32_t va = a.nodes()[static_cast<size_t>(na)];
    const int32_t vb = b.nodes()[static_cast<size_t>(nb)];
    auto describe = [](const rt::OctreeOrder& t, int32_t v) {
        if (v >= 0) return std::string("a tree");
        if (v == -1) return std::string("empty");
        const size_t at = static_cast<size_t>(-2 - static_cast<int64_t>(v));
        std::ostringstream s;
        s << "set {";
        for (int64_t i = 1; i <= t.sets()[at]; ++i)
            s << (i > 1 ? " " : "") << t.sets()[at + static_cast<size_t>(i)];
        s << "}";
        return s.str();
    };
    const std::string da = describe(a, va), db = describe(b, vb);
    if (va >= 0 && vb >= 0) {
        for (int i = 0; i < 8; ++i) {
            std::string d = first_difference(a, b, va + i, vb + i, path + std::to_string(i));
            if (!d.empty()) return d;
        }
        return "";
    }
    if (da == db) return "";
    return "at /" + path + ": built " + da + ", oconv " + db;
}

void same_as_oconv(const std::string& rad, const std::string& oct) {
    INFO(rad);
    const rt::Scene scene = rt::read_scene({kOct + rad}, options());
    const rt::Scene stock = rt::read_scene({kOct + oct}, options());
    REQUIRE(stock.octree);
    REQUIRE_FALSE(scene.octree);
    const rt::OctreeOrder built = rt::build_oconv_tree(scene);
    const rt::OctreeOrder& want = *stock.octree;
    CHECK(built.origin().x == want.origin().x);
    CHECK(built.origin().y == want.origin().y);
    CHECK(built.origin().z == want.origin().z);
    CHECK(built.size() == want.size());
    CHECK(first_difference(built, want, 0, 0, "") == "");
    CHECK(built.nodes() == want.nodes());
    CHECK(built.sets() == want.sets());
    // The same objects by the same numbers: every surface rendered keeps the number oconv gave.
    REQUIRE(scene.surfaces.size() == stock.surfaces.size());
    for (size_t i = 0; i < scene.surfaces.size(); ++i)
        CHECK(scene.surfaces[i].object == stock.surfaces[i].object);
    REQUIRE(scene.instances.size() == stock.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i)
        CHECK(scene.instances[i]->object == stock.instances[i]->object);
}

using qsr_test::mismatches;
using qsr_test::stock_hits;

} // namespace

TEST_CASE("the tree built for scene files is the one oconv writes, node by node") {
    // The .oct files: stock oconv 6.1 (-f for all but instances.oct) from these .rad files.
    same_as_oconv("twofaces.rad", "twofaces.oct");   // faces and spheres, divided near the square
    same_as_oconv("rules.rad", "rules.oct");         // faces and spheres, modifiers between
    same_as_oconv("objects.rad", "objects.oct");     // a genbox box, a sphere, a cone and a ring
    same_as_oconv("instances.rad", "instances.oct"); // five instances, a face, a sphere
    // !genbox, !xform arrays and aliases; its !xform commands name files in its own folder.
    char here[4096];
    REQUIRE(getcwd(here, sizeof here));
    REQUIRE(chdir((kOct + "../reference").c_str()) == 0);
    same_as_oconv("../reference/xform_alias.rad", "xform_alias_frozen.oct");
    REQUIRE(chdir(here) == 0);
}

TEST_CASE("oconv's limits: fewer objects a voxel divide it further, a coarser resolution less") {
    const rt::Scene scene = rt::read_scene({kOct + "twofaces.rad"}, options());
    const size_t dflt = rt::build_oconv_tree(scene).nodes().size();
    rt::OconvLimits few;
    few.objects = 2;
    CHECK(rt::build_oconv_tree(scene, few).nodes().size() > dflt);
    rt::OconvLimits coarse;
    coarse.resolution = 2; // voxels no smaller than half the cube: one division at most
    CHECK(rt::build_oconv_tree(scene, coarse).nodes().size() == 9);
}

TEST_CASE("ties in scene files follow the tree oconv would build, as stock's from its octree") {
    // The rays and stock's names are those octree_order_test.cpp checks the octrees with.
    for (const char* f : {"twofaces", "instances"}) {
        INFO(f);
        rt::Scene scene = rt::read_scene({kOct + f + std::string(".rad")}, options());
        REQUIRE(scene.oconv_tree);
        const auto rays = stock_hits(kOct + f + std::string("_hits.txt"));
        REQUIRE(rays.size() >= 59);
        CHECK(mismatches(scene, rays) == 0);
    }
}

TEST_CASE("an octree's own tree is used as read; a scene without ties never builds one") {
    rt::Scene oct = rt::read_scene({kOct + "twofaces.oct"}, options());
    CHECK_FALSE(oct.oconv_tree);
    CHECK(rt::voxel_order(oct) == oct.octree.get());
    rt::Scene rad = rt::read_scene_text("void plastic g 0 0 5 .5 .5 .5 0 0\n"
                                        "g sphere s 0 0 4 0 0 0 1\n",
                                        "one.rad");
    REQUIRE(rad.oconv_tree);
    CHECK(rad.surfaces[0].object == 1); // the material is object 0, as oconv counts
    const rt::OctreeOrder* t = rt::voxel_order(rad);
    REQUIRE(t);
    // One sphere: a single voxel holding it, the cube its box grown by oconv's margin of 1e-5.
    CHECK(t->nodes().size() == 1);
    CHECK(t->objects() == std::vector<int64_t>{1});
    CHECK(t->size() == Approx(2 + 2e-5).epsilon(1e-12));
    CHECK(t->origin().x == Approx(-1 - 1e-5).epsilon(1e-12));
}
