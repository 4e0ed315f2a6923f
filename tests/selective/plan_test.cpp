// plan_test.cpp: the selective modes' plans: every sample once, in row units sorted by pixel.
#include "selective/plan.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>

using qsr_test::constant_guide;

namespace {

// A guide with one edge pixel per 16 x 16 block, off its corner.
rt::Guide dotted_guide(int w, int h) {
    rt::Guide g = constant_guide(w, h, 0);
    for (int r = 5; r < h; r += 16)
        for (int x = 3; x < w; x += 16) g.v[static_cast<size_t>(r) * w + x] = 1;
    return g;
}

// Every unit's samples lie in its rows, sorted by row then column; each sampled pixel once.
void check_units(const qsr::Plan& p) {
    REQUIRE(p.unit_row.front() == 0);
    REQUIRE(p.unit_row.back() == p.height);
    REQUIRE(p.unit_samples.size() + 1 == p.unit_row.size());
    uint64_t n = 0;
    std::vector<int> seen(static_cast<size_t>(p.width) * p.height, 0);
    for (size_t u = 0; u < p.unit_samples.size(); ++u) {
        const auto& ss = p.unit_samples[u];
        for (size_t i = 0; i < ss.size(); ++i) {
            REQUIRE(ss[i].row >= p.unit_row[u]);
            REQUIRE(ss[i].row < p.unit_row[u + 1]);
            REQUIRE(qsr::unit_of(p, ss[i].row) == u);
            if (i > 0) REQUIRE((ss[i - 1].row < ss[i].row || (ss[i - 1].row == ss[i].row && ss[i - 1].x < ss[i].x)));
            ++seen[static_cast<size_t>(ss[i].row) * p.width + ss[i].x];
        }
        n += ss.size();
    }
    REQUIRE(n == p.samples);
    for (size_t i = 0; i < seen.size(); ++i) REQUIRE(seen[i] == p.sampled[i]);
}

} // namespace

TEST_CASE("mode names", "[plan]") {
    REQUIRE(std::string(qsr::mode_name(qsr::Mode::Quadtree)) == "quadtree");
    REQUIRE(std::string(qsr::mode_name(qsr::Mode::Adaptive)) == "adaptive");
    REQUIRE(std::string(qsr::mode_name(qsr::Mode::Corners)) == "corners");
    REQUIRE(std::string(qsr::mode_name(qsr::Mode::Full)) == "full");
}

TEST_CASE("the quadtree plan: one sample per leaf, in units of 8 rows", "[plan]") {
    const rt::Guide g = dotted_guide(70, 45);
    qsr::SelectiveOptions o;
    const qsr::Plan p = qsr::make_plan(g, o, 0.67, 5);
    REQUIRE(p.sparse());
    REQUIRE_FALSE(p.interpolated());
    REQUIRE(p.samples == rt::quadtree_leaves(g, o.qt).size());
    REQUIRE(p.unit_row == std::vector<int>{0, 8, 16, 24, 32, 40, 45});
    check_units(p);
    // Each sample is its leaf's, and lands inside it.
    for (const rt::Leaf& l : p.leaves) {
        const rt::Sample s = rt::leaf_sample(l, g.height, 0.67, 5);
        REQUIRE(p.sampled[static_cast<size_t>(s.row) * g.width + s.x] == 1);
    }
    REQUIRE(p.fraction() == Approx(static_cast<double>(p.samples) / (70.0 * 45.0)));
}

TEST_CASE("the full plan traces every pixel in -ps 1's bands of 4 rows", "[plan]") {
    qsr::SelectiveOptions o;
    o.mode = qsr::Mode::Full;
    const qsr::Plan p = qsr::make_plan(constant_guide(20, 10, 0), o, 0, 0);
    REQUIRE(p.samples == 200);
    REQUIRE(p.fraction() == 1.0);
    REQUIRE(p.unit_row == std::vector<int>{0, 4, 8, 10});
    check_units(p);
}

TEST_CASE("the adaptive plan traces what adaptive_plan marks, one unit per band of blocks", "[plan]") {
    const rt::Guide g = dotted_guide(41, 30);
    qsr::SelectiveOptions o;
    o.mode = qsr::Mode::Adaptive;
    const qsr::Plan p = qsr::make_plan(g, o, 0.5, 9);
    const rt::AdaptivePlan ap = rt::adaptive_plan(g, o.qt.threshold);
    REQUIRE(p.interpolated());
    REQUIRE(p.needs_next());
    REQUIRE(p.sampled == ap.traced);
    REQUIRE(p.samples == ap.traced_count);
    std::vector<int> rows = ap.grid_rows;
    rows.back() = 30; // the last grid row joins the last band
    REQUIRE(p.unit_row == rows);
    check_units(p);
}

TEST_CASE("the corners plan is made as it traces: the plan holds its size only", "[plan]") {
    qsr::SelectiveOptions o;
    o.mode = qsr::Mode::Corners;
    const qsr::Plan p = qsr::make_plan(dotted_guide(33, 17), o, 0.67, 0);
    REQUIRE(p.mode == qsr::Mode::Corners);
    REQUIRE(p.width == 33);
    REQUIRE(p.height == 17);
    REQUIRE(p.samples == 0);
    REQUIRE(p.unit_samples.empty());
    REQUIRE(std::count(p.sampled.begin(), p.sampled.end(), 1) == 0);
}
