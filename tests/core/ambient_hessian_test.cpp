// ambient_hessian_test.cpp: the Hessian radii's maths against analytic answers: eigen pairs of
// known matrices, a rectangle's form factor and its derivatives against finite differences, the
// radii under a uniform sky and a uniform ceiling, and the occluder limit by a wall.
#include "rtrace_core/ambient_hemi.h"
#include "rtrace_core/ambient_hessian.h"
#include "rtrace_core/options.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace rt;

namespace {

// The polygon's edge terms summed: its form factor and derivatives from the point at x.
EdgeTerm polygon(const std::vector<Vec3>& p, const Vec3& x) {
    EdgeTerm s;
    const Vec3 n(0, 0, 1), u(1, 0, 0), w(0, 1, 0);
    for (size_t i = 0; i < p.size(); ++i) {
        EdgeTerm e = edge_term(p[i] - x, p[(i + 1) % p.size()] - x, n, u, w);
        s.f += e.f;
        for (int k = 0; k < 2; ++k)
            s.g[k] += e.g[k];
        for (int k = 0; k < 3; ++k)
            s.h[k] += e.h[k];
    }
    return s;
}

// Form factor from a point below one corner of an a x b rectangle parallel to its plane at
// height c (Howell's catalogue, C-11).
double corner_ff(double a, double b, double c) {
    const double X = a / c, Y = b / c;
    return (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
            Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y))) /
           (2 * kPi);
}

// Hit points of an n x n hemisphere grid (cell centres) on the plane z = h, or at distance far
// where the plane is missed.
std::vector<Vec3> ceiling(int n, double h, double far = 0) {
    const HemiLayout& lay = HemiLayout::get(HemiLayout::Square, n, n);
    std::vector<Vec3> p;
    for (int i = 0; i < n * n; ++i) {
        const Vec3 d = lay.direction(i, 0.5, 0.5);
        p.push_back(far > 0 ? d * far : d * (h / d.z));
    }
    return p;
}

} // namespace

TEST_CASE("eigen_sym2: eigen pairs of known matrices", "[ambient][hessian]") {
    struct Case {
        double a, b, c, l0, l1;
    };
    for (Case k : {Case{3, 0, 1, 3, 1}, Case{2, 1, 2, 3, 1}, Case{1, 0, -4, -4, 1},
                   Case{0, 2, 0, 2, -2}, Case{-1, 0.5, 5, 5.0413812651491, -1.0413812651491}}) {
        CAPTURE(k.a, k.b, k.c);
        const Eigen2 e = eigen_sym2(k.a, k.b, k.c);
        REQUIRE(e.value[0] == Approx(k.l0));
        REQUIRE(e.value[1] == Approx(k.l1).margin(1e-12));
        for (int i = 0; i < 2; ++i) { // M v = l v, unit, and the two axes orthogonal
            const double x = e.axis[i][0], y = e.axis[i][1];
            REQUIRE(x * x + y * y == Approx(1));
            REQUIRE(k.a * x + k.b * y == Approx(e.value[i] * x).margin(1e-12));
            REQUIRE(k.b * x + k.c * y == Approx(e.value[i] * y).margin(1e-12));
        }
        REQUIRE(e.axis[0][0] * e.axis[1][0] + e.axis[0][1] * e.axis[1][1] ==
                Approx(0).margin(1e-12));
    }
    const Eigen2 e = eigen_sym2(2, 1, 2); // axis of 3 is (1, 1) / sqrt 2
    REQUIRE(std::fabs(e.axis[0][0]) == Approx(std::sqrt(0.5)));
    REQUIRE(e.axis[0][0] * e.axis[0][1] > 0);
}

TEST_CASE("edge_term: a rectangle's form factor, gradient and Hessian", "[ambient][hessian]") {
    // A 2 x 1.5 rectangle at height 1 with a corner above the origin (either turning sense).
    const std::vector<Vec3> rect = {{0, 0, 1}, {2, 0, 1}, {2, 1.5, 1}, {0, 1.5, 1}};
    const std::vector<Vec3> back(rect.rbegin(), rect.rend());
    REQUIRE(std::fabs(polygon(rect, Vec3()).f) == Approx(corner_ff(2, 1.5, 1)).epsilon(1e-10));
    REQUIRE(polygon(back, Vec3()).f == Approx(-polygon(rect, Vec3()).f).epsilon(1e-12));
    // Below its middle: four corner rectangles.
    REQUIRE(std::fabs(polygon(rect, Vec3(1, 0.75, 0)).f) ==
            Approx(4 * corner_ff(1, 0.75, 1)).epsilon(1e-10));
    // Derivatives against central differences of the form factor, at points inside, outside and
    // at an angle to the rectangle (a tilted one too).
    const std::vector<Vec3> tilt = {{-1, 0.2, 0.5}, {1.5, -0.3, 1.2}, {0.8, 2, 2.5}};
    for (const auto* poly : {&rect, &tilt})
        for (Vec3 x : {Vec3(0.3, 0.4, 0), Vec3(-1.2, 2.5, 0), Vec3(3, -1, 0.4)}) {
            CAPTURE(x.x, x.y, x.z);
            const EdgeTerm t = polygon(*poly, x);
            const double d = 1e-4;
            auto F = [&](double du, double dw) { return polygon(*poly, x + Vec3(du, dw, 0)).f; };
            const double fu = (F(d, 0) - F(-d, 0)) / (2 * d), fw = (F(0, d) - F(0, -d)) / (2 * d);
            const double fuu = (F(d, 0) - 2 * t.f + F(-d, 0)) / (d * d);
            const double fww = (F(0, d) - 2 * t.f + F(0, -d)) / (d * d);
            const double fuw = (F(d, d) - F(d, -d) - F(-d, d) + F(-d, -d)) / (4 * d * d);
            const double scale = std::fabs(t.h[0]) + std::fabs(t.h[2]) + 1e-3;
            REQUIRE(t.g[0] == Approx(fu).margin(1e-7));
            REQUIRE(t.g[1] == Approx(fw).margin(1e-7));
            REQUIRE(t.h[0] == Approx(fuu).margin(1e-4 * scale));
            REQUIRE(t.h[1] == Approx(fuw).margin(1e-4 * scale));
            REQUIRE(t.h[2] == Approx(fww).margin(1e-4 * scale));
        }
    // An edge that points at the point (no angle) adds nothing and no NaN.
    const EdgeTerm z =
        edge_term(Vec3(1, 0, 1), Vec3(2, 0, 2), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0));
    REQUIRE(z.f == 0);
    REQUIRE(z.h[0] == 0);
}

TEST_CASE("hessian radii: uniform sky, uniform ceiling, symmetry", "[ambient][hessian]") {
    const int n = 16;
    const Vec3 nrm(0, 0, 1), u(1, 0, 0), w(0, 1, 0);
    const std::vector<double> one(n * n, 1.0);
    // Under a uniform sky (every sample far away) the field is flat: the largest radii.
    const IrradianceField sky = triangle_field(n, ceiling(n, 0, 1e4), one, nrm, u, w);
    // The triangles between the cell centres cover all but the outer half cell of the disk.
    REQUIRE(sky.e == Approx((15.0 / 16) * (15.0 / 16)).epsilon(0.01));
    AnisoRadii r = hessian_radii(sky, u, w, 0.01, 0.64, 1, true);
    REQUIRE(r.r[0] == 0.64);
    REQUIRE(r.r[1] == 0.64);
    // Under a uniform ceiling at height h: the sampled patch's rim makes a Hessian that goes as
    // 1/h^2, so the radii, (4 / |lambda|)^(1/4), go as sqrt(h) (as stock 6.1's do: they are not
    // scale-free); the grid is symmetric, so they are nearly equal.
    double r1 = 0;
    for (double h : {1.0, 2.0}) {
        const IrradianceField c = triangle_field(n, ceiling(n, h), one, nrm, u, w);
        REQUIRE(c.e == Approx(sky.e).epsilon(1e-6)); // the same directions: the same form factor
        REQUIRE(std::fabs(c.g[0]) < 1e-9);
        REQUIRE(std::fabs(c.g[1]) < 1e-9);
        r = hessian_radii(c, u, w, 1e-3, 1e3, 1, true);
        REQUIRE(r.r[0] == Approx(r.r[1]).epsilon(0.05));
        REQUIRE(r.r[0] > h); // a far larger radius than the split sphere's h
        if (h == 1)
            r1 = r.r[0];
        else
            REQUIRE(r.r[0] == Approx(std::sqrt(2.0) * r1).epsilon(1e-6));
        // The -ar limits, and the weight: radii over sqrt(weight).
        r = hessian_radii(c, u, w, 1e-3, 0.5 * h, 1, true);
        REQUIRE(r.r[0] == 0.5 * h);
        const AnisoRadii rw = hessian_radii(c, u, w, 1e-3, 1e3, 0.25, true);
        REQUIRE(rw.r[0] == Approx(2 * hessian_radii(c, u, w, 1e-3, 1e3, 1, true).r[0]));
    }
    // Brightness curving up along x (1 + 0.3 x^2 on the ceiling): the Hessian's larger eigenvalue
    // lies along x, so the smaller radius does; no gradient at the centre, by symmetry.
    std::vector<Vec3> pts = ceiling(n, 1);
    std::vector<double> bowl(n * n), ramp(n * n);
    for (int i = 0; i < n * n; ++i) {
        bowl[i] = 1 + 0.3 * pts[i].x * pts[i].x;
        ramp[i] = 1 + 0.9 * std::tanh(2 * pts[i].x);
    }
    const IrradianceField b = triangle_field(n, pts, bowl, nrm, u, w);
    REQUIRE(std::fabs(b.g[0]) < 1e-3 * b.e);
    r = hessian_radii(b, u, w, 1e-3, 1e3, 1, true);
    REQUIRE(std::fabs(r.axis[0].x) > 0.99);
    REQUIRE(r.r[0] < 0.9 * r.r[1]);
    REQUIRE(r.r[1] <= 2 * r.r[0]);
    // A steep ramp along x: the gradient points up it and limits the radii below the uniform
    // ceiling's (the gradient then changes the value by at most 1 within them).
    const IrradianceField g = triangle_field(n, pts, ramp, nrm, u, w);
    REQUIRE(g.g[0] > 0.5);
    REQUIRE(std::fabs(g.g[1]) < 0.2 * g.g[0]); // the diagonals all run one way: not quite 0
    r = hessian_radii(g, u, w, 1e-3, 1e3, 1, true);
    REQUIRE(r.r[0] < 0.9 * r1);
    REQUIRE(r.gpos[0] * r.gpos[0] * r.r[0] * r.r[0] + r.gpos[1] * r.gpos[1] * r.r[1] * r.r[1] <=
            1 + 1e-9);
}

TEST_CASE("limit_by_occluders: a wall limits the radius toward it", "[ambient][hessian]") {
    // A point on the floor 0.3 from the wall x = 0.3; radii 5 with aa 0.2 reach 1.
    const double wall = 0.3, aa = 0.2;
    std::vector<Vec3> horizon;
    for (int k = -40; k <= 40; ++k) {
        const double phi = k * kPi / 90; // -80 .. 80 degrees, seen from the point
        horizon.push_back(Vec3(wall, wall * std::tan(phi), 0.02));
    }
    horizon.push_back(Vec3(-3, 0, 0.1));   // an occluder beyond the reach changes nothing
    for (int turn = 0; turn < 2; ++turn) { // axes along the wall's normal first or second
        AnisoRadii r;
        r.r[0] = r.r[1] = 5;
        r.axis[turn] = Vec3(1, 0, 0);
        r.axis[1 - turn] = Vec3(0, 1, 0);
        limit_by_occluders(r, horizon, 2.5, aa, 0.01);
        REQUIRE(r.r[turn] == Approx(wall / aa));
        REQUIRE(r.r[1 - turn] == 5);
        for (const Vec3& q : horizon) { // no occluder left inside the reach
            const double x = dot(q, r.axis[0]) / r.r[0], y = dot(q, r.axis[1]) / r.r[1];
            REQUIRE(x * x + y * y >= aa * aa * (1 - 1e-9));
        }
    }
    // A low ceiling (within the reach): everything is near, nothing is limited; nor below minr.
    AnisoRadii r;
    r.r[0] = r.r[1] = 5;
    r.axis[0] = Vec3(1, 0, 0);
    r.axis[1] = Vec3(0, 1, 0);
    limit_by_occluders(r, horizon, 0.9, aa, 0.01);
    REQUIRE(r.r[0] == 5);
    limit_by_occluders(r, horizon, 2.5, aa, 2.0);
    REQUIRE(r.r[0] == 2.0);
}

TEST_CASE("ambient hessian: -aH parses as Radiance's switches do and shows in -defaults",
          "[ambient][hessian][options]") {
    RenderOptions r;
    REQUIRE(r.ah); // the default, as stock 6.1's
    CHECK(defaults_text(r, PictureOptions())
              .find("-aH+\t\t\t\t# Hessian (anisotropic) ambient radii\n") != std::string::npos);
    const Args a = {"-aH-", "-aH+", "-aH"};
    CHECK(parse_render_option(r, a, 0) == 0);
    CHECK_FALSE(r.ah);
    CHECK(defaults_text(r, PictureOptions()).find("-aH-\t\t\t\t# split-sphere ambient radii\n") !=
          std::string::npos);
    CHECK(parse_render_option(r, a, 1) == 0);
    CHECK(r.ah);
    CHECK(parse_render_option(r, a, 2) == 0); // a bare switch toggles
    CHECK_FALSE(r.ah);
}
