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

TEST_CASE("edge counts over a guide read in bands", "[sampling_plan]") {
    std::mt19937 gen(2);
    std::uniform_real_distribution<float> u(0, 1);
    Guide g = constant_guide(37, 203, 0);
    for (auto& v : g.v) v = u(gen);
    const rt::EdgeCount whole(g, 0.7);
    rt::GuideRows rows(g);
    rt::EdgeBands bands(rows, 0.7, 8);
    // Rectangles a band or two tall, moving down the picture as a render's would, and now and
    // then one over most of the picture (read without being kept).
    std::uniform_int_distribution<int> X(-3, 40), H(1, 12), Up(0, 16);
    int at = -3;
    for (int k = 0; k < 2000; ++k) {
        int x0 = X(gen), x1 = X(gen);
        int r0 = at - Up(gen), r1 = r0 + H(gen);
        if (k % 97 == 0) r0 = -2, r1 = 210;
        REQUIRE(bands.count(x0, r0, x1, r1) == whole.count(x0, r0, x1, r1));
        at += k % 10 == 0;
        bands.release_below(at - 20);
    }
    REQUIRE(at > 190);
    REQUIRE(bands.most_held() <= 6); // (20 + 16 + 12) rows of 8-row bands, not the 26 bands
}
