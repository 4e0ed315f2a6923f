// adaptive_plan_test.cpp: srpict's 4x4 adaptive plan over a guide and its interpolation.
#include "rtrace_core/error.h"
#include "selective/adaptive_plan.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using qsr_test::constant_guide;
using rt::Guide;

TEST_CASE("adaptive plan: corners of 4x4 blocks, interpolation where the guide is quiet", "[sampling_plan]") {
    SECTION("no edges: the block corners only") {
        auto p = rt::adaptive_plan(constant_guide(21, 10, 0), 0.1);
        // Columns 0 4 8 12 16 20, rows 0 4 8 9.
        REQUIRE(p.grid_rows == std::vector<int>{0, 4, 8, 9});
        REQUIRE(p.traced_count == 6 * 4);
        for (int r = 0; r < 10; ++r)
            for (int x = 0; x < 21; ++x) {
                const bool corner = x % 4 == 0 && (r % 4 == 0 || r == 9);
                const size_t i = static_cast<size_t>(r) * 21 + x;
                REQUIRE(static_cast<bool>(p.traced[i]) == corner);
                REQUIRE((p.owner[i] < 0) == corner);
            }
    }
    SECTION("all edges: every pixel") {
        auto p = rt::adaptive_plan(constant_guide(21, 10, 1), 0.1);
        REQUIRE(p.traced_count == 210);
        REQUIRE(p.cells.empty());
    }
    SECTION("one edge pixel: the quarters of its block that hold it, traced in full") {
        Guide g = constant_guide(16, 16, 0);
        g.v[6 * 16 + 5] = 1; // column 5, row 6: inside the block [4,8] x [4,8] only
        auto p = rt::adaptive_plan(g, 0.1);
        // Grid columns and rows 0 4 8 12 15; the block splits at column 6 and row 6, and the two
        // quarters holding (5, 6) split down to single pixels: columns 4-6, rows 4-8. The other
        // two quarters add only their shared midpoint (8, 6).
        uint64_t n = 0;
        for (int r = 0; r < 16; ++r)
            for (int x = 0; x < 16; ++x) {
                const bool grid = (x % 4 == 0 || x == 15) && (r % 4 == 0 || r == 15);
                const bool split = (x >= 4 && x <= 6 && r >= 4 && r <= 8) || (x == 8 && r == 6);
                INFO("pixel " << x << "," << r);
                REQUIRE(static_cast<bool>(p.traced[static_cast<size_t>(r) * 16 + x]) == (grid || split));
                n += grid || split;
            }
        REQUIRE(p.traced_count == n);
        REQUIRE(n == 25 + 14);
    }
    SECTION("every untraced pixel is interpolated from a cell that holds it, weights summing to 1") {
        std::mt19937 gen(3);
        std::uniform_real_distribution<float> u(0, 1);
        Guide g = constant_guide(53, 37, 0);
        for (auto& v : g.v) v = u(gen) < 0.03f ? 1.0f : 0.0f;
        auto p = rt::adaptive_plan(g, 0.5);
        for (int r = 0; r < 37; ++r)
            for (int x = 0; x < 53; ++x) {
                const size_t i = static_cast<size_t>(r) * 53 + x;
                if (p.traced[i]) continue;
                REQUIRE(p.owner[i] >= 0);
                const auto& c = p.cells[p.owner[i]];
                REQUIRE((x >= c.xa && x <= c.xb && r >= c.ra && r <= c.rb));
                for (int cr : {c.ra, c.rb})
                    for (int cx : {c.xa, c.xb}) REQUIRE(p.traced[static_cast<size_t>(cr) * 53 + cx]);
                // The cell holds no edge: the guide decided, not the samples.
                for (int rr = c.ra; rr <= c.rb; ++rr)
                    for (int xx = c.xa; xx <= c.xb; ++xx) REQUIRE(g.at(xx, rr) == 0.0f);
                double w[4];
                p.weights(c, x, r, w);
                REQUIRE(w[0] + w[1] + w[2] + w[3] == Approx(1.0));
            }
        // Every edge pixel is traced.
        for (int r = 0; r < 37; ++r)
            for (int x = 0; x < 53; ++x)
                if (g.at(x, r) > 0.5f) REQUIRE(p.traced[static_cast<size_t>(r) * 53 + x]);
    }
    SECTION("a picture one pixel wide") {
        auto p = rt::adaptive_plan(constant_guide(1, 9, 0), 0.1);
        REQUIRE(p.traced_count == 3); // rows 0 4 8
        REQUIRE(p.owner[2] >= 0);
    }
}
