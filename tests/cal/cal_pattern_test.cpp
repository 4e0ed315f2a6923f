// cal_pattern_test.cpp: patterns as the renderer uses them: ray values in the pattern's
// transformed space, file search, rayinit.cal from qsr's lib folder.
#include "rtrace_core/cal/cal_pattern.h"
#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <unistd.h>

using namespace rt::cal;
using rt::Vec3;

namespace {
SearchPath lib_only() {
    return SearchPath{{QSR_SOURCE_DIR "/lib"}};
}

// A ray from o along d (normalised here) hitting the plane z=0 from above.
RayState floor_hit(Vec3 o, Vec3 d) {
    double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    d = d / len;
    RayState r;
    double t = -o.z / d.z;
    r.dir = d;
    r.normal = Vec3(0, 0, 1);
    r.point = o + d * t;
    r.dist = t;
    r.shadow_dist = t;
    r.rdot = -d.z;
    return r;
}
} // namespace

TEST_CASE("ray values in a transformed pattern agree with stock rtrace", "[cal][pattern]") {
    CalFiles files(lib_only());
    Pattern::Spec spec;
    spec.exprs = {"noise3(Px,Py,Pz)+Dx*.1+Dy*.01+Nx*.3+T*.001+Ix*.5+Jy*.2+Tx*.05"};
    spec.xform = {"-rz", "30", "-t", "1", "2", "0", "-s", "2", "-rx", "10"};
    Pattern p = Pattern::compile(files, spec);
    // Made with stock Radiance 6.1: `void brightfunc pat 12 <the expression> . <the transform>`
    // on a glow of radiance 1 over the plane z=0, `rtrace -h -ov -ab 0` for these rays.
    struct Ref {
        Vec3 o, d;
        double v;
    } refs[] = {{{0.3, 0.7, 1}, {0.1, 0.2, -1}, 4.865167e-01},
                {{-2.25, 5.5, 3}, {0, 0, -1}, 2.872054e-01},
                {{10.125, -3.75, 2}, {-0.3, 0.1, -1}, 6.348602e-01}};
    Context c;
    for (const Ref& r : refs) {
        p.set_ray(c, floor_hit(r.o, r.d));
        CHECK(p.eval(c, 0) == Approx(r.v).epsilon(2e-6));
    }
}

TEST_CASE("channels follow stock's definitions", "[cal][pattern]") {
    CalFiles files(lib_only());
    Pattern::Spec spec;
    spec.exprs = {"Px", "Dz", "S", "Tx", "Ix", "Jy", "T", "Rdot", "U", "arg(0)", "$7"};
    spec.xform = {"-t", "3", "0", "0", "-s", "4"};
    spec.real_args = {1, 2};
    Pattern p = Pattern::compile(files, spec);
    Context c;
    p.set_ray(c, floor_hit({5, 1, 2}, {0, 0, -1}));
    // The pattern space is world moved by 3, then scaled by 4: world = (pattern + 3) * 4.
    CHECK(p.eval(c, 0) == Approx(5 / 4.0 - 3)); // point in pattern space
    CHECK(p.eval(c, 1) == Approx(-1));          // directions stay unit
    CHECK(p.eval(c, 2) == Approx(0.25));        // S: pattern units per world unit
    CHECK(p.eval(c, 3) == Approx(-3));          // Tx: world origin in pattern space
    CHECK(p.eval(c, 4) == Approx(1));
    CHECK(p.eval(c, 5) == Approx(1));
    CHECK(p.eval(c, 6) == Approx(0.5)); // distance 2 in pattern units
    CHECK(p.eval(c, 7) == Approx(1));
    CHECK(p.eval(c, 8) == Approx(-1.75)); // rayinit.cal's U on a plane facing +z is Px
    CHECK(p.eval(c, 9) == 2);
    CHECK(p.eval(c, 10) == p.eval(c, 0)); // $7 is Px
    CHECK(p.program().is_constant(9));
}

TEST_CASE("pattern errors name their place", "[cal][pattern]") {
    CalFiles files(lib_only());
    Pattern::Spec spec;
    spec.source = "brightfunc \"sky\"";
    spec.exprs = {"Px +"};
    CHECK_THROWS_WITH(Pattern::compile(files, spec),
                      "brightfunc \"sky\":1:5: unexpected end of input");
    spec.exprs = {"Px"};
    spec.xform = {"-rz"};
    CHECK_THROWS_WITH(Pattern::compile(files, spec),
                      "bad transform: -rz needs 1 number (degrees), found none");
    spec.xform = {};
    spec.file = "nosuchfile.cal";
    CHECK_THROWS_WITH(Pattern::compile(files, spec),
                      "cannot find function file \"nosuchfile.cal\"");
    spec.file = "/dev/zero";
    CHECK_THROWS_WITH(Pattern::compile(files, spec), "\"/dev/zero\" is not a regular file");
}

TEST_CASE(
    "function files are found in the current folder then RAYPATH then qsr's lib and parsed once",
    "[cal][pattern]") {
    char tmpl[] = "/tmp/cal_pattern_testXXXXXX";
    REQUIRE(mkdtemp(tmpl));
    std::string dir = tmpl;
    std::ofstream(dir + "/mine.cal")
        << "bright = 3 * Px;\n{ a file's own PI hides rayinit's }\nPI = 4;\n";
    SearchPath sp{{dir, QSR_SOURCE_DIR "/lib"}};
    CHECK(sp.find("mine.cal") == dir + "/mine.cal");
    CHECK(sp.find("rayinit.cal") == QSR_SOURCE_DIR "/lib/rayinit.cal");
    CHECK(sp.find("absent.cal").empty());
    CalFiles files(sp);
    Pattern::Spec spec;
    spec.file = "mine.cal";
    spec.exprs = {"bright + PI", "PI`"};
    Pattern p = Pattern::compile(files, spec);
    Context c;
    p.set_ray(c, floor_hit({2, 0, 1}, {0, 0, -1}));
    CHECK(p.eval(c, 0) == 10);
    CHECK(p.eval(c, 1) == Approx(M_PI));
    CHECK(files.unit("mine.cal") == files.unit("mine.cal")); // one parse, shared
    CHECK(files.unit(".") == nullptr);                       // "." means no file
    // RAYPATH replaces "." and comes before qsr's lib.
    setenv("RAYPATH", dir.c_str(), 1);
    SearchPath env = SearchPath::standard();
    unsetenv("RAYPATH");
    REQUIRE(env.dirs.size() >= 2);
    CHECK(env.dirs[0] == dir);
    CHECK(!env.find("rayinit.cal").empty());
    std::remove((dir + "/mine.cal").c_str());
    rmdir(dir.c_str());
}

TEST_CASE("inverse_transform undoes the transform", "[cal][pattern]") {
    rt::Transform t = rt::transform_from_args({"-rx", "20", "-mz", "-t", "1", "2", "3", "-s", "3"});
    rt::Transform inv = inverse_transform(t);
    Vec3 p(0.3, -1.7, 2.2);
    Vec3 back = inv.point(t.point(p));
    CHECK(back.x == Approx(p.x));
    CHECK(back.y == Approx(p.y));
    CHECK(back.z == Approx(p.z));
    CHECK(std::fabs(inv.sca) == Approx(1 / 3.0));
}

TEST_CASE("qsr's skybright.cal gives stock's gensky skies", "[cal][pattern]") {
    // Made with stock Radiance 6.1: `gensky 3 21 12 -a 40 -o 0 -m 0 <type>`, its skyfunc on a
    // glow of radiance 1 on sources for sky and ground, `rtrace -h -ov -ab 0` from the origin in
    // these directions (stock's own skybright.cal). The ray at the sun is left out (it sees the
    // sun itself where the sky has one).
    const Vec3 dirs[] = {{0, 0, 1},     {0.3, -0.5, 0.4},  {0.032292, -0.647833, 0.761097},
                         {1, 0, 0.005}, {-0.2, 0.7, -0.3}, {-1, -1, 0.2}};
    struct Sky {
        const char* type;
        std::vector<double> args;
        double v[6]; // 0 where not compared
    } skies[] = {
        {"+s",
         {1, 1.090e+01, 2.300e+01, 6.505e-01, 0.032292, -0.647833, 0.761097},
         {1.089430e+01, 2.825276e+01, 0, 1.951964e+01, 2.299982e+01, 2.306991e+01}},
        {"-c",
         {2, 3.285e+01, 5.110e+00},
         {3.284998e+01, 2.333646e+01, 2.761779e+01, 8.524403e+00, 5.109765e+00, 1.350399e+01}},
        {"+i",
         {4, 2.187e+01, 7.683e+00, 9.717e-01, 0.032292, -0.647833, 0.761097},
         {2.186587e+01, 4.272033e+01, 0, 1.145270e+01, 7.682908e+00, 2.305413e+01}},
        {"-u",
         {3, 3.285e+01, 6.570e+00},
         {3.284998e+01, 3.284705e+01, 3.284972e+01, 2.165203e+01, 6.572469e+00, 3.133744e+01}},
    };
    CalFiles files(lib_only());
    for (const Sky& s : skies) {
        Pattern::Spec spec;
        spec.file = "skybright.cal";
        spec.exprs = {"skybr"};
        spec.real_args = s.args;
        Pattern p = Pattern::compile(files, spec);
        Context c;
        for (int i = 0; i < 6; ++i) {
            if (s.v[i] == 0) continue;
            INFO(s.type << " direction " << i);
            RayState r;
            r.dir = normalized(dirs[i]);
            r.normal = -r.dir;
            r.rdot = 1;
            p.set_ray(c, r);
            CHECK(p.eval(c, 0) == Approx(s.v[i]).epsilon(2e-6));
        }
        CHECK(c.warning_count == 0);
    }
}
