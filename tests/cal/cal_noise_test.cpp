// cal_noise_test.cpp: noise3, its gradient and fnoise3 against values from stock Radiance.
#include "rtrace_core/cal/cal_noise.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace rt::cal;

namespace {
// Made with stock Radiance 6.1's rtrace (/work/stock/build/bin) and its rayinit.cal: one scene
// per function, `void brightfunc pat 2 F(Px,Py,Px*.37+Py*1.3) .` on a glow of radiance 1 over
// the plane z=0, rays from (x,y,1) straight down, `rtrace -h -ov -ab 0`; the value printed is
// the function at (x, y, x*.37+y*1.3). rtrace prints 7 digits through single-precision colour.
struct Ref {
    double x, y, noise3, fnoise3, nx, ny, nz;
};
const Ref kRef[] = {
    {0.3, 0.7, -3.455287e-01, -1.950422e-01, 7.454957e-01, 6.169198e-01, -9.375913e-02},
    {-2.25, 5.5, -3.497081e-01, -4.598866e-01, 2.764298e-01, -4.114970e-01, -7.425075e-01},
    {10.125, -3.75, -4.058311e-01, -1.061976e-01, 5.156358e-01, -1.287764e+00, 9.672410e-01},
    {0.001, 0.002, 3.970169e-03, -2.812414e-01, 9.999819e-01, -9.222792e-05, 1.000219e+00},
    {123.456, -78.9, -3.738242e-01, -6.324116e-01, -3.589051e-01, 1.269911e+00, 2.048284e-01},
    {-0.5, -0.25, -8.738748e-01, -3.565483e-01, 9.583404e-02, 3.883397e-01, -1.321046e-01},
    {3, 4, -3.770925e-01, -7.148728e-01, 2.192538e-06, -6.468850e-01, -1.169376e+00},
    {7.77, 1.11, -3.654357e-01, 2.839324e-02, -1.467715e-02, -7.243331e-01, -1.406515e-01},
};
// Agreement to the printed digits (and float rounding), relative, with a floor near zero.
bool close(double got, double want) {
    return std::fabs(got - want) <= 2e-6 * std::max(std::fabs(want), 1e-2);
}
} // namespace

TEST_CASE("noise3 and noise3x/y/z and fnoise3 give stock Radiance's values", "[cal][noise]") {
    for (const Ref& r : kRef) {
        double z = r.x * .37 + r.y * 1.3;
        INFO("at " << r.x << " " << r.y << " " << z);
        CHECK(close(perlin_noise(r.x, r.y, z), r.noise3));
        CHECK(close(fractal_noise(r.x, r.y, z), r.fnoise3));
        CHECK(close(perlin_noise_slope(r.x, r.y, z, 0), r.nx));
        CHECK(close(perlin_noise_slope(r.x, r.y, z, 1), r.ny));
        CHECK(close(perlin_noise_slope(r.x, r.y, z, 2), r.nz));
    }
}

// The slopes reuse the point's cube for the step back, except where the step leaves it: both
// must be the backward difference of noise3 itself, to the last bit.
TEST_CASE("noise3x/y/z are noise3's backward differences, inside a cube and across its faces",
          "[cal][noise]") {
    const double step = .0005;
    for (int i = 0; i < 300; ++i) {
        double p[3] = {i * 0.731 - 40, i * -0.377 + 3, i * 0.119};
        if (i % 3 == 1) p[1] = std::floor(p[1]) + step * 0.5; // the step back crosses a face
        if (i % 3 == 2) p[2] = std::floor(p[2]) + step * 0.25;
        if (i % 50 == 7) p[0] = 2e9 + i; // beyond the period's plain range
        const double n = perlin_noise(p[0], p[1], p[2]);
        for (int axis = 0; axis < 3; ++axis) {
            double q[3] = {p[0], p[1], p[2]};
            q[axis] -= step;
            INFO("at " << p[0] << " " << p[1] << " " << p[2] << " axis " << axis);
            REQUIRE(perlin_noise_slope(p[0], p[1], p[2], axis) ==
                    (n - perlin_noise(q[0], q[1], q[2])) / step);
        }
    }
}

// fnoise3 reads the point only through its lattice cell (steps of 1/2000 from the unit cube
// holding it), which is what lets fractal_noise keep the values of cells it has met.
TEST_CASE("fnoise3 is constant on cells of 1/2000 and the same when asked again", "[cal][noise]") {
    const double x = 0.3 * 2000, y = 1.7 * 2000, z = -2.2 * 2000; // cell corners, in steps
    const double in_cell = fractal_noise((x + .25) / 2000, (y + .5) / 2000, (z - .75) / 2000);
    CHECK(in_cell == fractal_noise((x + .75) / 2000, (y + .125) / 2000, (z - .25) / 2000));
    CHECK(in_cell != fractal_noise((x + 1.5) / 2000, (y + .5) / 2000, (z - .75) / 2000));
    // Values first computed, then asked again after many other cells (in another order).
    std::vector<double> first;
    for (int i = 0; i < 2000; ++i)
        first.push_back(fractal_noise(i * 0.0137, 1.3 - i * 0.0071, i * 0.0029 - 2.2));
    for (int i = 1999; i >= 0; --i)
        REQUIRE(fractal_noise(i * 0.0137, 1.3 - i * 0.0071, i * 0.0029 - 2.2) ==
                first[static_cast<std::size_t>(i)]);
    for (const Ref& r : kRef) // and stock's values still, after all that
        CHECK(close(fractal_noise(r.x, r.y, r.x * .37 + r.y * 1.3), r.fnoise3));
}

// fractal_noise takes the processor's build (AVX2, its seeds hashed 16 a vector with AVX-512) and
// keeps cells; each must give the plain build's value to the last bit, and so must the entries a
// compiled pattern calls.
TEST_CASE("fnoise3's builds and entries agree to the bit", "[cal][noise]") {
    const NoiseAt at = fractal_noise_at();
    for (int i = 0; i < 3000; ++i) {
        const double p[3] = {i * 0.00731 - 4.1, 7.3 - i * 0.00377, i * 0.0119 - 11.7};
        INFO("at " << p[0] << " " << p[1] << " " << p[2]);
        const double want = fractal_noise_portable(p[0], p[1], p[2]);
        REQUIRE(fractal_noise(p[0], p[1], p[2]) == want);
        REQUIRE(at(p, 0) == want);
        for (int axis = 0; axis < 3; ++axis)
            REQUIRE(perlin_noise_slope_at(p, axis) == perlin_noise_slope(p[0], p[1], p[2], axis));
    }
    CHECK(fractal_noise_portable(1e16, 0, 0) == 0); // beyond the lattice's range, as fnoise3
}

// Both are documented as -1 to 1; improved noise peaks a little above 1 in theory (about
// 1.04), and the fractal's perturbations can add a few percent.
TEST_CASE("noise3 is zero on the integer lattice and bounded", "[cal][noise]") {
    CHECK(perlin_noise(0, 0, 0) == 0);
    CHECK(perlin_noise(3, -7, 12) == 0);
    for (int i = 0; i < 1000; ++i) {
        double x = i * 0.731, y = i * -0.377, z = i * 0.119;
        double n = perlin_noise(x, y, z), f = fractal_noise(x, y, z);
        REQUIRE(std::fabs(n) <= 1.05);
        REQUIRE(std::fabs(f) <= 1.1);
    }
}

TEST_CASE("rand is in 0 to 1 and a pure function of its argument", "[cal][noise]") {
    for (int i = -500; i < 500; ++i) {
        double r = cal_rand(i * 0.173);
        REQUIRE(r >= 0);
        REQUIRE(r < 1);
        REQUIRE(r == cal_rand(i * 0.173));
    }
    CHECK(cal_rand(1) != cal_rand(2));
}

TEST_CASE("rand gives stock's values", "[cal][noise]") {
    // Made with stock Radiance 6.1's rcalc:
    //   rcalc -n -od -e '$1=rand(.37);$2=rand(-12.5);$3=rand(1e6);$4=rand(0)' | od -t f8
    CHECK(cal_rand(.37) == 0.87737918109633029);
    CHECK(cal_rand(-12.5) == 0.0057098908291663975);
    CHECK(cal_rand(1e6) == 0.31236551299662096);
    CHECK(cal_rand(0) == 0.95447351649636403);
}
