// domain_transform_test.cpp: the domain transform's recursive filter (its kernel's peak, mass and
// variance, edges that stop it) and nconv's -M dt on analytic pictures: a step that does not
// bleed across its edge, a constant reproduced exactly, a ramp within a bound, a region without
// samples still filled, the same bytes on any thread count; the ramp also with the first-order
// correction (-F, on by default) and with -M dt1's fitted plane.
#include "recon/domain_transform.h"
#include "recon/nconv.h"
#include "recon/recon_test_helpers.h"
#include "recon/sampling.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace rt::recon;
using rt::Picture;

namespace {

// An edge map (no G-buffer) of value v where edge(x, y) holds.
GBuffer edge_map(int w, int h, float v, const std::function<bool(int, int)>& edge) {
    GBuffer g;
    g.width = w;
    g.height = h;
    g.edges.assign(static_cast<size_t>(w) * h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (edge(x, y)) g.edges[static_cast<size_t>(y) * w + x] = v;
    return g;
}

NconvOptions dt_options(int threads = 2, Method m = Method::DomainTransform) {
    NconvOptions o;
    o.method = m;
    o.threads = threads;
    return o;
}

// The largest relative difference from `want` over the pixels where `where` holds (channel 0).
double worst(const Picture& p, const std::function<bool(int, int)>& where,
             const std::function<double(int, int)>& want) {
    double e = 0;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x)
            if (where(x, y)) e = std::max(e, std::fabs(p.px(x, y)[0] - want(x, y)) / want(x, y));
    return e;
}

} // namespace

TEST_CASE("recursive filter: a lone sample keeps the peak weight; mass 1, variance sigma^2",
          "[domain_transform]") {
    const int n = 241, c = n / 2;
    for (double sigma : {2.0, 6.0, 15.0}) {
        INFO("sigma " << sigma);
        Plane4 p(n, n);
        p.px(c, c)[3] = 1.0f;
        std::vector<double> flat(static_cast<size_t>(n) * n, 1.0);
        recursive_filter(p, flat, flat, sigma, 3, 2);
        CHECK(p.px(c, c)[3] == Approx(recursive_filter_peak(sigma, 3)).epsilon(1e-4));
        double mass = 0, var = 0;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double v = p.px(x, y)[3];
                CHECK(v >= 0.0);
                mass += v;
                var += v * (x - c) * (x - c);
            }
        CHECK(mass == Approx(1.0).epsilon(1e-4));
        CHECK(var / mass == Approx(sigma * sigma).epsilon(1e-3));
    }
}

TEST_CASE("recursive filter: nothing crosses an edge", "[domain_transform]") {
    const int W = 100, H = 20;
    Plane4 p(W, H);
    for (int y = 0; y < H; ++y)
        p.px(70, y)[0] = p.px(70, y)[3] = 1.0f; // a column of samples right of x = 50
    std::vector<double> dx(static_cast<size_t>(W) * H, 1.0), dy = dx;
    for (int y = 0; y < H; ++y)
        dx[static_cast<size_t>(y) * W + 50] = 1e12; // between x = 49 and 50
    recursive_filter(p, dx, dy, 30.0, 3, 2);
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < 50; ++x)
            REQUIRE(p.px(x, y)[3] == 0.0f);
        CHECK(p.px(50, y)[3] > 0.0f);
    }
}

TEST_CASE("dt: a step sampled on both sides of its edge does not bleed across it",
          "[domain_transform]") {
    // 2 left of x = 48, 50 from there on (other channels other values); the edge map marks the
    // two columns beside the step, which are not sampled here.
    const int W = 96, H = 64;
    auto left = [](int x, int) { return x < 47; };
    auto right = [](int x, int) { return x > 48; };
    Picture full = full_picture(W, H, [](int x, int, float* c) {
        c[0] = x < 48 ? 2.0f : 50.0f, c[1] = x < 48 ? 0.1f : 3.0f, c[2] = 1.0f;
    });
    std::vector<uint8_t> mask = random_mask(W, H, 0.05, 4);
    for (int y = 0; y < H; ++y)
        mask[static_cast<size_t>(y) * W + 47] = mask[static_cast<size_t>(y) * W + 48] = 0;
    GBuffer g = edge_map(W, H, 0.7f, [](int x, int) { return x == 47 || x == 48; });
    Picture sparse = make_sparse(full, mask);
    auto step = [](int x, int) { return x < 48 ? 2.0 : 50.0; };
    for (Method m : {Method::DomainTransform, Method::DomainTransformLinear}) {
        INFO(method_name(m));
        Picture dt = reconstruct(sparse, dt_options(2, m), &g);
        check_sane(sparse, dt);
        CHECK(worst(dt, left, step) < 1e-5);
        CHECK(worst(dt, right, step) < 1e-5);
    }
    // Plain normalized convolution on the same samples smears the step by far more.
    NconvOptions nc;
    Picture plain = reconstruct(sparse, nc);
    CHECK(worst(plain, left, step) > 0.1);
    // Below the threshold the map is no edge, and the step bleeds.
    NconvOptions weak = dt_options();
    weak.edge_threshold = 0.8;
    CHECK(worst(reconstruct(sparse, weak, &g), left, step) > 0.1);
}

TEST_CASE("dt: an edge pixel that is not a sample takes the edge-ignoring fill",
          "[domain_transform]") {
    // One column of edge pixels (x = 48), bright (100) above y = 32 and dim (1) below, as where
    // a light's outline meets another edge; only every fourth of its pixels is a sample (as
    // the quadtree's -En 4 leaves). The band straddles the edge, on neither side of it: its
    // other pixels take -M vnc's values, and off the band both sides keep their own value (5).
    const int W = 96, H = 64;
    Picture full = full_picture(W, H, [](int x, int y, float* c) {
        c[0] = c[1] = c[2] = x == 48 ? (y < 32 ? 100.0f : 1.0f) : 5.0f;
    });
    std::vector<uint8_t> mask = random_mask(W, H, 0.08, 6);
    for (int y = 0; y < H; ++y)
        mask[static_cast<size_t>(y) * W + 48] = y % 4 == 1;
    GBuffer g = edge_map(W, H, 1.0f, [](int x, int) { return x == 48; });
    Picture sparse = make_sparse(full, mask);
    Picture dt = reconstruct(sparse, dt_options(), &g);
    check_sane(sparse, dt);
    NconvOptions vnc;
    vnc.method = Method::VariableScale;
    Picture fill = reconstruct(sparse, vnc);
    size_t differ = 0;
    for (int y = 0; y < H; ++y)
        differ += dt.px(48, y)[0] != fill.px(48, y)[0];
    CHECK(differ == 0);
    CHECK(worst(
              dt, [](int x, int) { return x != 48; }, [](int, int) { return 5.0; }) < 1e-5);
}

TEST_CASE("dt: a G-buffer's object boundary stops it as an edge map does", "[domain_transform]") {
    const int W = 96, H = 48;
    Picture full = full_picture(
        W, H, [](int x, int, float* c) { c[0] = c[1] = c[2] = x < 40 ? 1.0f : 30.0f; });
    Picture sparse = make_sparse(full, random_mask(W, H, 0.06, 9));
    GBuffer g;
    g.width = W;
    g.height = H;
    g.id.resize(static_cast<size_t>(W) * H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            g.id[static_cast<size_t>(y) * W + x] = x < 40 ? 1.0f : 2.0f;
    Picture dt = reconstruct(sparse, dt_options(), &g);
    check_sane(sparse, dt);
    auto step = [](int x, int) { return x < 40 ? 1.0 : 30.0; };
    CHECK(worst(
              dt, [](int, int) { return true; }, step) < 1e-5);
}

TEST_CASE("dt: a constant picture is reproduced exactly", "[domain_transform]") {
    const int W = 120, H = 80;
    Picture full =
        full_picture(W, H, [](int, int, float* c) { c[0] = 0.3f, c[1] = 1.7f, c[2] = 12.0f; });
    Picture sparse = make_sparse(full, random_mask(W, H, 0.03, 17));
    // Edges everywhere at random (isolated pixels, a diagonal, a ring with nothing sampled in
    // it): they split the picture, and every part still takes the one value.
    GBuffer g = edge_map(W, H, 1.0f, [](int x, int y) {
        const bool ring = (x == 20 || x == 30) && y >= 20 && y <= 30;
        const bool ring2 = (y == 20 || y == 30) && x >= 20 && x <= 30;
        return ring || ring2 || x == y || (x * 7 + y * 13) % 29 == 0;
    });
    for (int threads : {1, 3}) {
        const Method m = threads == 1 ? Method::DomainTransform : Method::DomainTransformLinear;
        Picture dt = reconstruct(sparse, dt_options(threads, m), &g);
        check_sane(sparse, dt);
        for (size_t i = 0; i < dt.rgb.size(); i += 3) {
            REQUIRE(dt.rgb[i] == Approx(0.3f).epsilon(1e-5));
            REQUIRE(dt.rgb[i + 1] == Approx(1.7f).epsilon(1e-5));
            REQUIRE(dt.rgb[i + 2] == Approx(12.0f).epsilon(1e-5));
        }
    }
}

TEST_CASE("dt: a ramp is reproduced within a bound", "[domain_transform]") {
    // f = 1 + 0.02 x + 0.01 y sampled every 4 pixels, no edges. The kernel is symmetric, so away
    // from the borders (6 sigma: its tail beyond is under 1e-4 of it) the samples' weighted mean
    // sits within a tenth of a pixel of the pixel (not exactly on it: the kernel's cusp, sampled
    // on the lattice off its centre), and a linear function comes back within a tenth of a
    // pixel's change. Within a few sigma of a border the window holds samples on one side only,
    // and the estimate lags by at most about the slope times sigma.
    const int W = 128, H = 96;
    auto f = [](int x, int y) { return 1.0 + 0.02 * x + 0.01 * y; };
    Picture full = full_picture(
        W, H, [&](int x, int y, float* c) { c[0] = c[1] = c[2] = static_cast<float>(f(x, y)); });
    std::vector<uint8_t> mask(static_cast<size_t>(W) * H, 0);
    for (int y = 2; y < H; y += 4)
        for (int x = 2; x < W; x += 4)
            mask[static_cast<size_t>(y) * W + x] = 1;
    Picture sparse = make_sparse(full, mask);
    GBuffer g = edge_map(W, H, 1.0f, [](int, int) { return false; });
    // Zeroth order (-F-), then with the first-order correction (the default), which takes the
    // remaining offset out: in the interior the ramp comes back to float precision.
    for (bool first : {false, true}) {
        NconvOptions o = dt_options();
        o.first_order = first;
        NconvReport rep;
        Picture dt = reconstruct(sparse, o, &g, &rep);
        check_sane(sparse, dt);
        REQUIRE(rep.sigma == Approx(4.0));
        const double border = 6 * rep.sigma, slope = 0.02 + 0.01;
        double inner = 0, all = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const double e = std::fabs(dt.px(x, y)[0] - f(x, y));
                all = std::max(all, e);
                if (x >= border && x < W - border && y >= border && y < H - border)
                    inner = std::max(inner, e);
            }
        INFO((first ? "first" : "zeroth") << " order: inner " << inner << ", everywhere " << all);
        CHECK(inner < (first ? 1e-5 : 0.1 * slope));
        CHECK(all < slope * rep.sigma);
    }
}

TEST_CASE("dt1: a plane fitted to the samples reproduces a ramp up to the borders",
          "[domain_transform]") {
    // The same ramp as above beside an edge: f = 1 + 0.02 x + 0.01 y left of x = 64, a flat 40
    // right of it, the edge map marking x = 63 and 64 (sampled). The weighted least-squares
    // plane of dt1 fits a linear function exactly wherever its samples span two dimensions, up
    // to the bias of its regularization (0.1 square pixels against a covariance of sigma^2 or
    // about half that at a border): near borders and the edge too, where dt's correction,
    // bounded by its neighbours' estimates, leaves most of the lag.
    const int W = 128, H = 96;
    auto f = [](int x, int y) { return x < 64 ? 1.0 + 0.02 * x + 0.01 * y : 40.0; };
    Picture full = full_picture(
        W, H, [&](int x, int y, float* c) { c[0] = c[1] = c[2] = static_cast<float>(f(x, y)); });
    std::vector<uint8_t> mask(static_cast<size_t>(W) * H, 0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            mask[static_cast<size_t>(y) * W + x] = (x % 4 == 2 && y % 4 == 2) || x == 63 || x == 64;
    Picture sparse = make_sparse(full, mask);
    GBuffer g = edge_map(W, H, 1.0f, [](int x, int) { return x == 63 || x == 64; });
    double err[2] = {0, 0};
    for (Method m : {Method::DomainTransform, Method::DomainTransformLinear}) {
        Picture dt = reconstruct(sparse, dt_options(2, m), &g);
        check_sane(sparse, dt);
        double& e = err[m == Method::DomainTransformLinear];
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < 63; ++x)
                if (f(x, y) >= f(2, 2)) // below the smallest sample the output range clamps
                    e = std::max(e, std::fabs(dt.px(x, y)[0] - f(x, y)));
        CHECK(worst(
                  dt, [](int x, int) { return x > 64; }, [](int, int) { return 40.0; }) < 1e-5);
    }
    INFO("largest error left of the edge: dt " << err[0] << ", dt1 " << err[1]);
    CHECK(err[1] < 0.005);
    CHECK(err[1] < 0.2 * err[0]);
}

TEST_CASE("dt: a region with no samples inside its edges is still filled", "[domain_transform]") {
    // A 16x16 square walled in by edge pixels, nothing sampled inside or on the wall: the
    // transform cannot reach it, and the edge-ignoring fallback fills it with the samples'
    // values; outside, the wall keeps the values exact.
    const int W = 96, H = 64;
    auto inside = [](int x, int y) { return x >= 40 && x < 56 && y >= 24 && y < 40; };
    auto wall = [](int x, int y) {
        return x >= 39 && x <= 56 && y >= 23 && y <= 40 &&
               !(x >= 40 && x < 56 && y >= 24 && y < 40);
    };
    Picture full = full_picture(
        W, H, [&](int x, int y, float* c) { c[0] = c[1] = c[2] = inside(x, y) ? 7.0f : 2.0f; });
    std::vector<uint8_t> mask = random_mask(W, H, 0.1, 2);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (inside(x, y) || wall(x, y)) mask[static_cast<size_t>(y) * W + x] = 0;
    GBuffer g = edge_map(W, H, 1.0f, wall);
    Picture sparse = make_sparse(full, mask);
    NconvReport rep;
    Picture dt = reconstruct(sparse, dt_options(), &g, &rep);
    check_sane(sparse, dt); // finite everywhere, within the samples' range (all 2)
    CHECK(rep.levels > 1);  // the fallback pyramid was needed
    auto outside = [&](int x, int y) { return !inside(x, y) && !wall(x, y); };
    CHECK(worst(dt, outside, [](int, int) { return 2.0; }) < 1e-5);
}

TEST_CASE("dt: the same bytes on any thread count", "[domain_transform]") {
    const int W = 173, H = 91;
    Picture full = full_picture(W, H, [](int x, int y, float* c) {
        c[0] = static_cast<float>(1 + (x * y) % 17), c[1] = x < 90 ? 0.5f : 9.0f,
        c[2] = 0.01f * static_cast<float>(y);
    });
    Picture sparse = make_sparse(full, random_mask(W, H, 0.07, 31));
    GBuffer g = edge_map(W, H, 1.0f, [](int x, int y) { return x == 90 || (x + 2 * y) % 37 == 0; });
    for (Method m : {Method::DomainTransform, Method::DomainTransformLinear}) {
        const Picture one = reconstruct(sparse, dt_options(1, m), &g);
        for (int threads : {2, 3, 8}) {
            INFO(method_name(m) << ", " << threads << " threads");
            CHECK(reconstruct(sparse, dt_options(threads, m), &g).rgb == one.rgb);
        }
    }
}

TEST_CASE("dt: without a guide it is an error", "[domain_transform]") {
    Picture full = full_picture(20, 10, [](int, int, float* c) { c[0] = c[1] = c[2] = 1.0f; });
    Picture some = make_sparse(full, random_mask(20, 10, 0.2, 1));
    CHECK_THROWS_WITH(reconstruct(some, dt_options()),
                      "the domain-transform method needs an edge map or a G-buffer");
    CHECK_THROWS_WITH(reconstruct(some, dt_options(2, Method::DomainTransformLinear)),
                      "the domain-transform method needs an edge map or a G-buffer");
    CHECK(parse_method("dt") == Method::DomainTransform);
    CHECK(parse_method("dt1") == Method::DomainTransformLinear);
}
