// edge_count_test.cpp: the guide's edge pixels counted over rectangles.
#include "selective/edge_count.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

using qsr_test::constant_guide;
using rt::Guide;

TEST_CASE("edge counts over rectangles", "[sampling_plan]") {
    std::mt19937 gen(1);
    std::uniform_real_distribution<float> u(0, 1);
    Guide g = constant_guide(37, 23, 0);
    for (auto& v : g.v) v = u(gen);
    rt::EdgeCount ec(g, 0.7);
    std::uniform_int_distribution<int> X(-3, 40), R(-3, 26);
    for (int k = 0; k < 500; ++k) {
        int x0 = X(gen), x1 = X(gen), r0 = R(gen), r1 = R(gen);
        uint32_t n = 0;
        for (int r = std::max(r0, 0); r < std::min(r1, 23); ++r)
            for (int x = std::max(x0, 0); x < std::min(x1, 37); ++x) n += g.at(x, r) > 0.7f;
        REQUIRE(ec.count(x0, r0, x1, r1) == n);
    }
}
