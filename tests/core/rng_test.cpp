// rng_test.cpp: the random stream, pixel seeds and the -pj jitter every plan shares.
#include "rtrace_core/rng.h"

#include <catch2/catch.hpp>

#include <set>

TEST_CASE("pixel seeds differ by pixel and by frame seed", "[rng]") {
    std::set<uint64_t> seen;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) seen.insert(rt::pixel_seed(x, y, 0));
    REQUIRE(seen.size() == 64 * 64);
    REQUIRE(rt::pixel_seed(3, 4, 0) == rt::pixel_seed(3, 4, 0));
    REQUIRE(rt::pixel_seed(3, 4, 0) != rt::pixel_seed(3, 4, 1));
    REQUIRE(rt::pixel_seed(3, 4, 0) != rt::pixel_seed(4, 3, 0));
}

TEST_CASE("the stream lies in [0, 1) and repeats for its seed", "[rng]") {
    rt::Rng a(7), b(7), c(8);
    double sum = 0;
    bool differs = false;
    for (int i = 0; i < 10000; ++i) {
        const double v = a.next();
        REQUIRE(v >= 0);
        REQUIRE(v < 1);
        REQUIRE(v == b.next());
        differs |= v != c.next();
        sum += v;
    }
    REQUIRE(differs);
    REQUIRE(sum / 10000 == Approx(0.5).margin(0.02));
}

TEST_CASE("-pj jitter: pj times [-0.5, 0.5) in x then y, none at pj 0", "[rng]") {
    for (uint64_t s = 0; s < 1000; ++s) {
        const rt::Jitter j = rt::pixel_jitter(rt::pixel_seed(int(s), 0, 0), 0.67);
        REQUIRE(j.x > -0.335);
        REQUIRE(j.x <= 0.335);
        REQUIRE(j.y > -0.335);
        REQUIRE(j.y <= 0.335);
        // The draws of the pixel's own jitter stream, in order.
        rt::Rng jr(rt::pixel_seed(int(s), 0, 0) ^ 0xA5A5A5A5ull);
        const double dx = 0.67 * (0.5 - jr.next()), dy = 0.67 * (0.5 - jr.next());
        REQUIRE(j.x == dx);
        REQUIRE(j.y == dy);
        const rt::Jitter none = rt::pixel_jitter(rt::pixel_seed(int(s), 0, 0), 0);
        REQUIRE((none.x == 0 && none.y == 0));
    }
}
