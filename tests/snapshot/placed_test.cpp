// placed_test.cpp: instances and meshes flattened for instanced drawing: one file kept once, a
// group per replacing modifier, nested transforms composed, curved surfaces and mirrors copied
// into the world per placement, ids after every surface of the scene.
#include "rtrace_core/instance.h"
#include "rtrace_core/scene.h"
#include "snapshot/placed.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

using namespace rt;
using namespace rt::snap;

namespace {

std::string octrees() {
    return std::string(QSR_TEST_DATA) + "/octrees";
}

// The patterns' .cal files are found on RAYPATH, as stock finds them: the data folder, for one
// read.
Scene read(const std::string& file) {
    SceneReadOptions so;
    so.tools_dir = std::string(QSR_BUILD_DIR) + "/bin"; // objects.rad's !genbox | xform
    const char* old = std::getenv("RAYPATH");
    const std::string saved = old ? old : "";
    setenv("RAYPATH", octrees().c_str(), 1);
    auto restore = [&] { old ? setenv("RAYPATH", saved.c_str(), 1) : unsetenv("RAYPATH"); };
    try {
        Scene s = read_scene({octrees() + "/" + file}, so);
        restore();
        return s;
    } catch (...) {
        restore();
        throw;
    }
}

double distance(const Vec3& a, const Vec3& b) {
    return length(a - b);
}

} // namespace

TEST_CASE("five instances of one octree: one file, a group for the replacing modifier") {
    Scene scene = read("instances.rad");
    REQUIRE(scene.instances.size() == 5);
    const size_t own = scene.surfaces.size(); // floor and bulb
    REQUIRE(own == 2);
    std::string warning;
    Placements pl = place_instances(scene, true, 1000, &warning);
    CHECK(warning.empty());
    CHECK(pl.own_surfaces == own);
    REQUIRE(pl.files.size() == 1);
    REQUIRE(pl.list.size() == 5);
    REQUIRE(pl.groups.size() == 2);
    // objects.oct: a genbox box (six polygons) kept once; its sphere, cone and ring copied into
    // the world for each placement.
    const PlacedFile& f = pl.files[0];
    CHECK(f.flat.size() == 6);
    for (size_t i = 0; i < f.flat.size(); ++i) {
        CHECK(f.flat[i].type == SurfType::Polygon);
        CHECK(f.flat[i].index == static_cast<int>(i));
    }
    CHECK(scene.surfaces.size() == own + 5 * 3);
    CHECK(pl.instanced_surfaces() == 5 * 6);
    // inst_d (the fourth) has override_blue: its group and its copies take that material.
    const PlacedGroup& blue = pl.groups[static_cast<size_t>(pl.list[3].group)];
    REQUIRE(blue.mod != nullptr);
    CHECK(blue.mod->name == "override_blue");
    CHECK(blue.placements == std::vector<int>{3});
    CHECK(blue.material(f.flat[0]) == blue.mod);
    const PlacedGroup& own_mats = pl.groups[static_cast<size_t>(pl.list[0].group)];
    CHECK(own_mats.mod == nullptr);
    CHECK(own_mats.placements == std::vector<int>{0, 1, 2, 4});
    CHECK(own_mats.material(f.flat[0]) == f.flat[0].mat);
    for (size_t i = own; i < scene.surfaces.size(); ++i) {
        const Surface& s = scene.surfaces[i];
        CHECK(s.index == static_cast<int>(i));
        CHECK(s.type != SurfType::Polygon);
        const bool in_d = i >= own + 9 && i < own + 12;
        CHECK((s.mat->name == "override_blue") == in_d);
    }
    // The copied ball of inst_b (-rz 30 -t 2 0 0) is where its transform puts the original.
    const Instance& b = *scene.instances[1];
    const Surface* ball = nullptr;
    for (const Surface& s : b.obj->scene.surfaces)
        if (s.type == SurfType::Sphere) ball = &s;
    REQUIRE(ball != nullptr);
    const Surface& copied = scene.surfaces[own + 3];
    CHECK(copied.type == SurfType::Sphere);
    CHECK(distance(copied.p0, b.fwd.point(ball->p0)) < 1e-12);
    CHECK(distance(pl.list[1].xf.point(ball->p0), copied.p0) < 1e-12);
    // Ids: every surface of the scene first, then each placement's six.
    for (size_t k = 0; k < pl.list.size(); ++k)
        CHECK(pl.list[k].first_id == scene.surfaces.size() + 1 + 6 * k);
}

TEST_CASE("nested instances and meshes flatten depth first with composed transforms") {
    Scene scene = read("patinst.rad");
    // grid_a, grid_b (uvgrid.rtm), obj_a, obj_b (objpat.oct), nested (nest.oct, holding one
    // objpat), obj_grey (objpat under floor_grey).
    REQUIRE(scene.instances.size() == 6);
    Placements pl = place_instances(scene, true, 1000, nullptr);
    REQUIRE(pl.list.size() == 7);
    CHECK(pl.files.size() == 3);
    CHECK(pl.groups.size() == 4);
    auto file_of = [&](size_t k) {
        return pl.files[static_cast<size_t>(pl.groups[static_cast<size_t>(pl.list[k].group)].file)]
            .obj;
    };
    CHECK(file_of(0) == scene.instances[0]->obj.get());
    CHECK(file_of(1) == file_of(0));
    CHECK(file_of(2) == scene.instances[2]->obj.get());
    CHECK(file_of(4) == scene.instances[4]->obj.get());
    CHECK(file_of(5) == file_of(2)); // the objpat inside nest.oct
    CHECK(file_of(6) == file_of(2));
    // The mesh's triangles are its file's flat surfaces, with its own material.
    const PlacedFile& grid = pl.files[static_cast<size_t>(pl.groups[0].file)];
    CHECK(grid.flat.size() == scene.instances[0]->obj->mesh.tris.size());
    CHECK(grid.flat.size() == 72);
    CHECK(grid.flat[0].mat != nullptr);
    // nest.oct's inner instance (-s 0.7 -rz 30) then nested's own (-rz -50 -s 1.3 -t -1.5 2 0).
    const Instance& nested = *scene.instances[4];
    const Instance& inner = *nested.obj->scene.instances[0];
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.3, -0.7, 2)}) {
        const Vec3 want = nested.fwd.point(inner.fwd.point(p));
        CHECK(distance(pl.list[5].xf.point(p), want) < 1e-12);
    }
    CHECK(pl.list[5].xf.scale() == Approx(0.7 * 1.3));
    // obj_grey: the replacing modifier reaches the nested file's surfaces; the others keep their
    // own.
    const PlacedGroup& grey = pl.groups[static_cast<size_t>(pl.list[6].group)];
    REQUIRE(grey.mod != nullptr);
    CHECK(grey.mod->name == "floor_grey");
    CHECK(pl.groups[static_cast<size_t>(pl.list[5].group)].mod == nullptr);
    // Ids follow one another, placement by placement (nest.oct has no surfaces of its own).
    uint64_t id = scene.surfaces.size() + 1;
    for (const Placement& p : pl.list) {
        CHECK(p.first_id == id);
        id +=
            pl.files[static_cast<size_t>(pl.groups[static_cast<size_t>(p.group)].file)].flat.size();
    }
}

TEST_CASE("copies stop at the limit with a warning; what is copied per placement") {
    Scene scene = read("instances.rad");
    std::string warning;
    Placements pl = place_instances(scene, true, 4, &warning);
    CHECK(scene.surfaces.size() == 2 + 4);
    CHECK(warning == "11 curved surfaces and mirrors of instances and meshes not drawn (more "
                     "than 4 placed)");
    CHECK(pl.instanced_surfaces() == 30); // the flat surfaces need no limit

    Scene m = read_scene_text("void mirror glass_like\n0\n0\n3 .9 .9 .9\n"
                              "void plastic paint\n0\n0\n5 .5 .5 .5 0 0\n"
                              "void plastic shiny\n0\n0\n5 .5 .5 .5 .5 0\n"
                              "paint polygon p\n0\n0\n9 0 0 0 1 0 0 0 1 0\n"
                              "paint sphere s\n0\n0\n4 0 0 0 1\n",
                              "copies.rad");
    const Surface& poly = m.surfaces[0];
    const Surface& sphere = m.surfaces[1];
    auto mat = [&](const char* name) -> const Material& {
        for (const auto& x : m.materials)
            if (x->name == name) return *x;
        FAIL("no material " << name);
        return *m.materials[0];
    };
    CHECK_FALSE(placed_per_copy(poly, mat("paint"), true));
    CHECK(placed_per_copy(poly, mat("glass_like"), true)); // a planar mirror: a pass of its own
    CHECK_FALSE(placed_per_copy(poly, mat("glass_like"), false)); // -Rf-: no mirror passes
    CHECK(placed_per_copy(poly, mat("shiny"), true));             // pure specular plastic
    CHECK(placed_per_copy(sphere, mat("paint"), false)); // curved: its mesh follows the view
}
