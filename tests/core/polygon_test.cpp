// polygon_test.cpp: the polygon test's shortcut for rectangles (geometry.cpp, polygon_rect) takes
// exactly the outlines it holds for, and answers as the crossing test does, on the edges too.
#include "rtrace_core/geometry.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace {

rt::PolyData outline(const std::vector<std::pair<double, double>>& uv) {
    rt::PolyData pd;
    for (auto& p : uv) {
        pd.u.push_back(p.first - uv[0].first);
        pd.v.push_back(p.second - uv[0].second);
    }
    rt::polygon_rect(pd);
    return pd;
}

// The even-odd crossing test with the core's half-open rule, written apart as the oracle.
bool crossing(const std::vector<std::pair<double, double>>& uv, double x, double y) {
    bool in = false;
    for (size_t i = 0, j = uv.size() - 1; i < uv.size(); j = i++) {
        const double xi = uv[i].first - uv[0].first, yi = uv[i].second - uv[0].second;
        const double xj = uv[j].first - uv[0].first, yj = uv[j].second - uv[0].second;
        const double px = x - uv[0].first, py = y - uv[0].second;
        if ((yi > py) != (yj > py) && px < xj + (py - yj) * (xi - xj) / (yi - yj)) in = !in;
    }
    return in;
}

} // namespace

TEST_CASE("polygon: only outlines with two edges along v over one range take the range test") {
    CHECK(outline({{0, 0}, {1, 0}, {1, 2}, {0, 2}}).rect);
    CHECK(outline({{1, 2}, {1, 0}, {0, 0}, {0, 2}}).rect); // the other way round
    CHECK(outline({{0, 0}, {0, 2}, {1, 2}, {1, 0}}).rect); // starting on an edge along v
    const rt::PolyData r = outline({{0.5, -1}, {3, -1}, {3, 2}, {0.5, 2}});
    CHECK(r.ru0 != r.ru1);
    CHECK(r.rv0 == 0);
    CHECK(r.rv1 == 3);
    CHECK_FALSE(outline({{0, 0}, {1, 0}, {1.5, 2}, {0, 2}}).rect); // one edge slanted
    CHECK_FALSE(outline({{0, 0}, {1, 1}, {0, 2}, {-1, 1}}).rect);  // a diamond
    CHECK_FALSE(outline({{0, 0}, {1, 0}, {0, 2}}).rect);           // a triangle
    // An L: four edges along v over different ranges.
    CHECK_FALSE(outline({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}).rect);
}

TEST_CASE("polygon: rectangles are hit where the crossing test says, on their edges and corners") {
    // Rectangles in the three axis planes (each projected along its own normal), a rotated
    // square and an L, as scene polygons; rays along each normal through a lattice that holds
    // the edges' own coordinates exactly.
    struct Case {
        std::string verts;
        int axis; // the normal's axis
        std::vector<std::pair<double, double>> uv; // the outline in the projection the core uses
    };
    // The core projects along the normal's largest axis onto the next two axes in turn:
    // z -> (x, y), x -> (y, z), y -> (z, x).
    const std::vector<Case> cases = {
        {"0.25 0.5 0  1.5 0.5 0  1.5 1.75 0  0.25 1.75 0", 2,
         {{0.25, 0.5}, {1.5, 0.5}, {1.5, 1.75}, {0.25, 1.75}}},
        {"0 0.5 0.25  0 0.5 1.5  0 1.75 1.5  0 1.75 0.25", 0,
         {{0.5, 0.25}, {0.5, 1.5}, {1.75, 1.5}, {1.75, 0.25}}},
        {"0.25 0 1.5  1.5 0 1.5  1.5 0 0.25  0.25 0 0.25", 1,
         {{1.5, 0.25}, {1.5, 1.5}, {0.25, 1.5}, {0.25, 0.25}}},
        {"1 0.25 0  1.75 1 0  1 1.75 0  0.25 1 0", 2,
         {{1, 0.25}, {1.75, 1}, {1, 1.75}, {0.25, 1}}},
        {"0.25 0.25 0  1.75 0.25 0  1.75 1 0  1 1 0  1 1.75 0  0.25 1.75 0", 2,
         {{0.25, 0.25}, {1.75, 0.25}, {1.75, 1}, {1, 1}, {1, 1.75}, {0.25, 1.75}}},
    };
    for (const Case& c : cases) {
        const int n = static_cast<int>(c.uv.size()) * 3;
        const std::string text = "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey polygon p 0 0 " +
                                 std::to_string(n) + " " + c.verts + "\n";
        rt::Scene scene = rt::read_scene_text(text, "test.rad");
        rt::Bvh bvh;
        bvh.build(scene);
        int inside = 0, checked = 0;
        for (int i = 0; i <= 16; ++i)
            for (int j = 0; j <= 16; ++j) {
                const double a = i * 0.125, b = j * 0.125;
                rt::Vec3 o, d;
                // A point at (a, b) of the projection, one unit off the plane, looking back at it.
                if (c.axis == 2) o = rt::Vec3(a, b, 1), d = rt::Vec3(0, 0, -1);
                if (c.axis == 0) o = rt::Vec3(1, a, b), d = rt::Vec3(-1, 0, 0);
                if (c.axis == 1) o = rt::Vec3(b, 1, a), d = rt::Vec3(0, -1, 0);
                rt::Hit h;
                const bool hit = bvh.intersect(o, d, 0.0, -1, h);
                const bool want = crossing(c.uv, a, b);
                INFO(c.verts << " at " << a << " " << b);
                CHECK(hit == want);
                inside += want;
                ++checked;
            }
        CHECK(inside > 20); // the lattice meets each outline's inside, edges and corners
        CHECK(inside < checked);
    }
}
