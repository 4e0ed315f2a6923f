// external_test.cpp: a plan's rays for another renderer (-Er) and its colours back (-Ec).
#include "rtrace_core/error.h"
#include "selective/external.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <sstream>

using qsr_test::constant_guide;

namespace {

std::vector<float> colours(const std::string& text, uint64_t n) {
    std::istringstream in(text);
    return qsr::read_plan_colours(in, "c.txt", n);
}

std::string error_of(const std::string& text, uint64_t n) {
    try {
        colours(text, n);
    } catch (const rt::Error& e) {
        REQUIRE(e.kind() == rt::ErrorKind::User);
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("colours as rtrace -fa -ov writes them, with or without its header", "[external]") {
    REQUIRE(colours("1 2 3\n4 5 6\n", 2) == std::vector<float>{1, 2, 3, 4, 5, 6});
    REQUIRE(colours("#?RADIANCE\nrtrace -ov\nFORMAT=ascii\n\n 1\t2 3 \r\n\n-4 5 6\n", 2) ==
            std::vector<float>{1, 2, 3, 0, 5, 6}); // never a negative in a picture
    REQUIRE(error_of("#?RADIANCE\nFORMAT=float\n\n1 2 3\n", 1) ==
            "c.txt:2: the colours are FORMAT=float; -Ec reads ASCII (rtrace -fa -ov, or -faa)");
    REQUIRE(error_of("1 2 3\n4 5\n", 2) ==
            "c.txt:2: 2 values where a colour \"r g b\" was expected (rtrace -ov gives 3)");
    REQUIRE(error_of("1 2 3\n", 2) ==
            "c.txt:2: the colours end after 1 of the plan's 2 rays (one \"r g b\" line per -Er ray)");
    REQUIRE(error_of("1 2 3\n4 5 6\n", 1) == "c.txt:2: more colours than the plan's 1 rays");
    REQUIRE(error_of("1 x 3\n", 1) == "c.txt:1: bad colour value \"x\" (want r g b, as rtrace -fa -ov writes)");
}

TEST_CASE("the rays of a plan, one line per sample, and its colours back where they belong", "[external]") {
    qsr::SelectiveOptions o;
    const qsr::Plan p = qsr::make_plan(constant_guide(24, 16, 0), o, 0.67, 1); // 6 leaves
    rt::View v;
    rt::parse_view_string(v, "-vtv -vp 1 2 3 -vd 0 1 0 -vu 0 0 1 -vh 40 -vv 30", "test");
    REQUIRE(v.setup().empty());
    std::ostringstream rays;
    qsr::write_plan_rays(rays, p, v);
    std::istringstream in(rays.str());
    std::string line;
    size_t n = 0;
    while (std::getline(in, line)) {
        std::istringstream w(line);
        double d[6];
        for (double& x : d) REQUIRE(static_cast<bool>(w >> x));
        REQUIRE((d[0] == 1 && d[1] == 2 && d[2] == 3)); // from the view point
        REQUIRE(d[4] > 0);                              // forward
        ++n;
    }
    REQUIRE(n == p.samples);
    REQUIRE_FALSE(qsr::rays_need_limit(v));

    std::vector<float> c;
    for (uint64_t k = 0; k < p.samples; ++k) c.insert(c.end(), {float(k), 0.5f, 1.0f});
    int rows = 0;
    qsr::emit_plan_colours(p, c, 0, [&](int r, const float* rgb, const uint8_t* sampled) {
        REQUIRE(r == rows++);
        REQUIRE(sampled != nullptr);
        for (int x = 0; x < 24; ++x) {
            if (!sampled[x]) {
                REQUIRE(rgb[3 * x] == 0);
                continue;
            }
            // The k-th sample in plan order got the k-th colour.
            uint64_t k = 0;
            bool found = false;
            for (const auto& u : p.unit_samples)
                for (const rt::Sample& s : u) {
                    if (s.row == r && s.x == x) found = true;
                    if (!found) ++k;
                }
            REQUIRE(found);
            REQUIRE(rgb[3 * x] == float(k));
            REQUIRE(rgb[3 * x + 2] == 1.0f);
        }
    });
    REQUIRE(rows == 16);
}
