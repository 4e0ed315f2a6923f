// plan_header_test.cpp: the header lines of a selective picture, and the plan's pictures.
#include "selective/plan_header.h"
#include "selective/plan_pictures.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>

using qsr_test::constant_guide;

TEST_CASE("the header tells the guide, the mode with its options and the samples", "[plan_header]") {
    qsr::SelectiveOptions o;
    o.guide = "edges\nmap.pgm";
    qsr::Plan p = qsr::make_plan(constant_guide(16, 8, 0), o, 0, 0);
    REQUIRE(qsr::plan_header_lines(o, p, false) ==
            std::vector<std::string>{"GUIDE= edges map.pgm", "SAMPLING= quadtree -Et 0.1 -En 1 -Ex 8",
                                     "SAMPLED_PIXELS= 2", "SAMPLED_FRACTION= 0.0156"});
    o.refine = 0.25;
    REQUIRE(qsr::plan_header_lines(o, p, true)[1] == "SAMPLING= quadtree -Et 0.1 -En 1 -Ex 8 -Ea 16 -Ed 0.25");
    o.mode = qsr::Mode::Corners;
    REQUIRE(qsr::plan_header_lines(o, qsr::make_plan(constant_guide(16, 8, 0), o, 0, 0), false) ==
            std::vector<std::string>{"GUIDE= edges map.pgm", "SAMPLING= corners -Et 0.1 -En 1 -Ex 8 -Ed 0.25"});
    o.mode = qsr::Mode::Full;
    p = qsr::make_plan(constant_guide(16, 8, 0), o, 0, 0);
    REQUIRE(qsr::plan_header_lines(o, p, false) ==
            std::vector<std::string>{"GUIDE= edges map.pgm", "SAMPLING= full", "TRACED_PIXELS= 128",
                                     "SAMPLED_FRACTION= 1.0000"});
    o.mode = qsr::Mode::Adaptive;
    REQUIRE(qsr::plan_header_lines(o, qsr::make_plan(constant_guide(16, 8, 0), o, 0, 0), false)[1] ==
            "SAMPLING= adaptive -Et 0.1 (4x4 blocks)");
}

TEST_CASE("plan pictures: leaf outlines and the traced pixels", "[plan_pictures]") {
    qsr::SelectiveOptions o;
    const qsr::Plan p = qsr::make_plan(constant_guide(16, 8, 0), o, 0, 0); // two 8x8 leaves
    const std::vector<float> q = qsr::quadtree_picture(p);
    auto at = [&](int x, int r) { return q[static_cast<size_t>(r) * 16 + x]; };
    for (int x = 0; x < 16; ++x) REQUIRE((at(x, 0) == 1 && at(x, 7) == 1));
    for (int r = 0; r < 8; ++r) REQUIRE((at(0, r) == 1 && at(8, r) == 1 && at(15, r) == 1));
    REQUIRE(at(4, 4) == 0);
    REQUIRE(std::count(q.begin(), q.end(), 1.0f) == 16 * 2 + 6 * 3);
    const std::vector<float> s = qsr::samples_picture(p);
    REQUIRE(std::count(s.begin(), s.end(), 1.0f) == 2);
    for (size_t i = 0; i < s.size(); ++i) REQUIRE(s[i] == (p.sampled[i] ? 1.0f : 0.0f));
}
