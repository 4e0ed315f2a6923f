// hit_ties_test.cpp: stock's rules between two hits at (nearly) the same distance.
#include "rtrace_core/hit_ties.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <climits>

using rt::tie_second_wins;
using rt::TieHit;

namespace {
TieHit surface(double t, long rank, bool front = true, bool transparent = false) {
    TieHit h;
    h.t = t;
    h.rank = rank;
    h.front = front;
    h.transparent = transparent;
    return h;
}
TieHit placed(double t, long rank = 1000) {
    TieHit h = surface(t, rank);
    h.placed = true;
    return h;
}
} // namespace

TEST_CASE("a surface within FTINY wins or loses by its material, side and modifier, not distance") {
    // Beyond the window the nearer wins, whatever the rest.
    CHECK(tie_second_wins(surface(2.0, 5), surface(2.0 - 2e-6, 0)));
    CHECK_FALSE(tie_second_wins(surface(2.0, 0), surface(2.0 + 2e-6, 5)));
    // Within it: opaque over transparent, in either order and even when farther.
    CHECK(tie_second_wins(surface(2.0, 5, true, true), surface(2.0 + 5e-7, 0)));
    CHECK_FALSE(tie_second_wins(surface(2.0, 0), surface(2.0 - 5e-7, 5, true, true)));
    // Then the front over the back.
    CHECK(tie_second_wins(surface(2.0, 5, false), surface(2.0 + 5e-7, 0, true)));
    CHECK_FALSE(tie_second_wins(surface(2.0, 0, true), surface(2.0 - 5e-7, 5, false)));
    // Then the later modifier; of equal ones the first tested stays.
    CHECK(tie_second_wins(surface(2.0, 3), surface(2.0 + 5e-7, 4)));
    CHECK_FALSE(tie_second_wins(surface(2.0, 4), surface(2.0 - 5e-7, 3)));
    CHECK_FALSE(tie_second_wins(surface(2.0, 4), surface(2.0 - 5e-7, 4)));
}

TEST_CASE("an instance tested second replaces only a strictly nearer hit") {
    CHECK_FALSE(tie_second_wins(surface(3.0, 0), placed(3.0)));
    CHECK_FALSE(tie_second_wins(surface(3.0, 0), placed(3.0 * (1 - 1e-14)))); // our rounding
    CHECK(tie_second_wins(surface(3.0, 0), placed(3.0 - 1e-9)));
    CHECK_FALSE(tie_second_wins(placed(3.0), placed(3.0)));
    // Tested first, it is the hit a surface is judged against: a void instance's inner surface
    // was read after every object of the scene, so the surface loses a full tie.
    CHECK_FALSE(tie_second_wins(placed(3.0, LONG_MAX), surface(3.0, 7)));
    CHECK(tie_second_wins(placed(3.0, LONG_MAX), surface(3.0 - 2e-6, 7)));
}

TEST_CASE("stock's nominally transparent materials") {
    rt::Material m;
    for (auto t : {rt::MatType::Trans, rt::MatType::Glass, rt::MatType::Dielectric,
                   rt::MatType::Interface, rt::MatType::Trans2}) {
        m.type = t;
        CHECK(rt::tie_transparent(&m));
    }
    for (auto t : {rt::MatType::Plastic, rt::MatType::Metal, rt::MatType::Mirror,
                   rt::MatType::Light, rt::MatType::TransFunc, rt::MatType::TransData}) {
        m.type = t;
        CHECK_FALSE(rt::tie_transparent(&m));
    }
    m.type = rt::MatType::BrtdFunc; // transparent where a transmission is given
    m.sargs = {"rr", "rg", "rb", "0", "0", "0", "0", "0", "0", "f.cal"};
    CHECK_FALSE(rt::tie_transparent(&m));
    m.sargs[4] = "0.2";
    CHECK(rt::tie_transparent(&m));
    CHECK_FALSE(rt::tie_transparent(nullptr));
}
