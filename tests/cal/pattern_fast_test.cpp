// pattern_fast_test.cpp: the shortcuts patterns are evaluated by (shaped entries, arguments taken
// once for a colour's three, a chain of function patterns as one loop sharing its channels)
// give the general code's values to the bit, and its warnings and errors.
#include "rtrace_core/cal/cal_pattern.h"
#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/scene.h"

#include "scene_helpers.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

using namespace rt;
using namespace rt::cal;

namespace {
RayState hit_at(double x, double y, double z) {
    RayState r;
    r.dir = normalized(Vec3(0.3, -1, 0.2));
    r.normal = Vec3(0, 1, 0);
    r.point = Vec3(x, y, z);
    r.rdot = -dot(r.dir, r.normal);
    r.dist = 7.5;
    return r;
}
Pattern compile(const std::vector<std::string>& exprs) {
    CalFiles files;
    Pattern::Spec spec;
    spec.exprs = exprs;
    return Pattern::compile(files, spec);
}
} // namespace

// The same expressions with each wrapped in a call of an identity function (no longer of the
// shape, so evaluated as a tree): the values must agree exactly, the third entry (its arguments
// in another order than the second's) included.
TEST_CASE("shaped entries and shared arguments give the general code's values",
          "[cal][pattern]") {
    const std::vector<std::string> exprs = {
        ".05*noise3x(Px/20,Py/20,Pz/20)", ".05*noise3y(Px/20,Py/20,Pz/20)",
        ".05*noise3z(Py/20,Px/20,Pz/20)", ".8+.2*fnoise3(Px/40,Py/40,Pz/40)",
        "noise3(Px*3,Py*3,Pz*3)",         "sqrt(Px-2)"};
    std::vector<std::string> wrapped;
    for (const std::string& e : exprs)
        wrapped.push_back("id(" + e + ")");
    CalFiles files;
    Pattern fast = compile(exprs);
    Pattern::Spec spec;
    spec.exprs = wrapped;
    // id() from a file of ours: a user function, which no shape holds.
    char tmpl[] = "/tmp/pattern_fast_testXXXXXX";
    REQUIRE(mkdtemp(tmpl));
    const std::string cal = std::string(tmpl) + "/id.cal";
    FILE* f = std::fopen(cal.c_str(), "w");
    REQUIRE(f);
    std::fputs("id(x) = x;\n", f);
    std::fclose(f);
    spec.file = cal;
    Pattern slow = Pattern::compile(files, spec);
    Context a, b;
    for (int i = 0; i < 200; ++i) {
        const RayState r = hit_at(i * 2.37 - 150, i * 0.41 + 1, 30 - i * 1.13);
        fast.set_ray(a, r);
        slow.set_ray(b, r);
        double got[3], want[3];
        fast.eval(a, 0, 3, got);
        slow.eval(b, 0, 3, want);
        for (int k = 0; k < 3; ++k)
            REQUIRE(got[k] == want[k]);
        for (std::size_t k = 3; k < exprs.size(); ++k)
            REQUIRE(fast.eval(a, k) == slow.eval(b, k));
    }
    // sqrt of a negative: the same warning, and 0, both ways.
    CHECK(a.warning_count == b.warning_count);
    CHECK(a.warning_count > 0);
    CHECK(a.warnings.front() == b.warnings.front());
    std::remove(cal.c_str());
    rmdir(tmpl);
}

// A chain of a texfunc over a brightfunc: color() outside instances takes the loop, inside an
// instance (an identity frame) the recursive evaluation; colour and perturbation must agree.
TEST_CASE("a flat chain of function patterns gives the recursive evaluation's colour and "
          "perturbation",
          "[cal][pattern]") {
    Scene s = read_scene_text(
        "void brightfunc noise\n2 .8+.2*fnoise3(Px/40,Py/40,Pz/40) .\n0\n0\n"
        "noise texfunc bumps\n4 .05*noise3x(Px/20,Py/20,Pz/20) .05*noise3y(Px/20,Py/20,Pz/20)\n"
        "\t.05*noise3z(Px/20,Py/20,Pz/20) .\n0\n0\n"
        "bumps colorfunc tint\n4 1 Dz*Dz 1-T/100 .\n0\n0\n"
        "tint plastic red 0 0 5 .5 .2 .1 0 0\n",
        "chain.rad");
    const PatternModifier* chain = qsr_test::material(s, "red").pattern;
    REQUIRE(chain);
    REQUIRE(chain->flat.size() == 3);
    const ObjectFrame identity;
    for (int i = 0; i < 100; ++i) {
        const RayState r = hit_at(i * 5.1 - 200, i * 0.7, i * 3.3 - 90);
        Vec3 pf, pr;
        const Color cf = s.patterns->color(chain, r, &pf);
        const Color cr = s.patterns->color(chain, r, &pr, &identity);
        for (int k = 0; k < 3; ++k)
            REQUIRE(cf[k] == cr[k]);
        REQUIRE(pf.x == pr.x);
        REQUIRE(pf.y == pr.y);
        REQUIRE(pf.z == pr.z);
        // Without a use for the perturbation (a light): the colour alone, the same.
        const Color cl = s.patterns->color(chain, r);
        for (int k = 0; k < 3; ++k)
            REQUIRE(cl[k] == cf[k]);
    }
}

// An error met while evaluating is named by every modifier from the one that failed outward,
// as the recursive evaluation names it.
TEST_CASE("a flat chain's run-time errors name the modifiers as the recursion does",
          "[cal][pattern]") {
    Scene s = read_scene_text("void brightfunc inner\n2 arg(3)*Px .\n0\n1 2\n"
                              "inner brightfunc outer\n2 Py .\n0\n0\n"
                              "outer plastic red 0 0 5 .5 .2 .1 0 0\n",
                              "err.rad");
    const PatternModifier* chain = qsr_test::material(s, "red").pattern;
    REQUIRE(chain);
    REQUIRE(chain->flat.size() == 2);
    const ObjectFrame identity;
    std::string flat, recursive;
    try {
        s.patterns->color(chain, hit_at(1, 2, 3));
    } catch (const Error& e) {
        flat = e.what();
    }
    try {
        s.patterns->color(chain, hit_at(1, 2, 3), nullptr, &identity);
    } catch (const Error& e) {
        recursive = e.what();
    }
    CHECK_FALSE(flat.empty());
    CHECK(flat == recursive);
    CHECK(flat.find("brightfunc \"inner\"") != std::string::npos);
    CHECK(flat.find("brightfunc \"outer\"") != std::string::npos);
}
