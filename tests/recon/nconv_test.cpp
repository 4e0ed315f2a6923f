// nconv_test.cpp: reconstruction methods on synthetic sparse pictures: the stability cases of
// docs/recon.md (one sample, every pixel, one border, 1e-6..1e6), exactness at samples, edge-aware
// behaviour on a synthetic G-buffer, and the error paths.
#include "recon/nconv.h"
#include "recon/recon_test_helpers.h"
#include "recon/sampling.h"
#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

using namespace rt::recon;
using rt::Picture;

namespace {

const Method kAll[] = {Method::Plain,    Method::VariableScale,   Method::EdgeAware,
                       Method::PushPull, Method::DomainTransform, Method::DomainTransformLinear};

// A G-buffer of one flat surface (same id, depth, normal, albedo everywhere) unless split.
GBuffer flat_gbuffer(int w, int h, int split_x = -1) {
    GBuffer g;
    g.width = w;
    g.height = h;
    const size_t n = static_cast<size_t>(w) * h;
    g.depth.assign(n, 5.0f);
    g.normal.assign(3 * n, 0.0f);
    g.albedo.assign(3 * n, 0.5f);
    g.id.assign(n, 1.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            size_t i = static_cast<size_t>(y) * w + x;
            g.normal[3 * i + 2] = 1.0f;
            if (split_x >= 0 && x >= split_x) {
                g.id[i] = 2.0f;
                g.depth[i] = 3.0f;
            }
        }
    return g;
}

Picture run(const Picture& sparse, Method m, const GBuffer* g = nullptr, NconvReport* rep = nullptr,
            double sigma = 0) {
    NconvOptions o;
    o.method = m;
    o.sigma = sigma;
    o.threads = 2;
    GBuffer flat;
    if ((m == Method::EdgeAware || m == Method::DomainTransform ||
         m == Method::DomainTransformLinear) &&
        !g) {
        flat = flat_gbuffer(sparse.width, sparse.height);
        g = &flat;
    }
    return reconstruct(sparse, o, g, rep);
}

} // namespace

TEST_CASE("a single sample fills the whole picture with its value", "[nconv]") {
    for (int w : {1, 7, 64, 200}) {
        int h = w == 1 ? 1 : w / 2 + 3;
        Picture full =
            full_picture(w, h, [](int, int, float* c) { c[0] = 0.2f, c[1] = 3.0f, c[2] = 40.0f; });
        std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
        mask[static_cast<size_t>(h / 3) * w + w / 4] = 1;
        Picture sparse = make_sparse(full, mask);
        for (Method m : kAll) {
            INFO(method_name(m) << " " << w << "x" << h);
            Picture out = run(sparse, m);
            check_sane(sparse, out);
            for (size_t i = 0; i < out.rgb.size(); i += 3) {
                REQUIRE(out.rgb[i] == Approx(0.2f).epsilon(1e-5));
                REQUIRE(out.rgb[i + 2] == Approx(40.0f).epsilon(1e-5));
            }
        }
    }
}

TEST_CASE("with every pixel sampled the output is the input exactly", "[nconv]") {
    Picture full = full_picture(97, 61, [](int x, int y, float* c) {
        c[0] = static_cast<float>(x * y) * 0.01f, c[1] = 1e-3f * x, c[2] = y % 2 ? 5.0f : 0.0f;
    });
    Picture sparse = make_sparse(full, std::vector<uint8_t>(97 * 61, 1));
    for (Method m : kAll) {
        INFO(method_name(m));
        Picture out = run(sparse, m);
        CHECK(out.rgb == full.rgb);
    }
}

TEST_CASE("samples only on one border still fill the picture", "[nconv]") {
    const int W = 120, H = 90;
    Picture full = full_picture(
        W, H, [](int x, int, float* c) { c[0] = 1.0f + x, c[1] = 2.0f, c[2] = 0.5f + 0.01f * x; });
    for (int side = 0; side < 2; ++side) {
        std::vector<uint8_t> mask(W * H, 0);
        for (int i = 0; i < (side == 0 ? W : H); ++i) {
            if (side == 0)
                mask[static_cast<size_t>(H - 1) * W + i] = 1; // bottom row
            else
                mask[static_cast<size_t>(i) * W] = 1; // left column
        }
        Picture sparse = make_sparse(full, mask);
        for (Method m : kAll) {
            INFO(method_name(m) << " side " << side);
            Picture out = run(sparse, m);
            check_sane(sparse, out);
            // Plain NC keeps the samples' left-to-right trend far from the sampled row; the
            // pyramid methods (and edge-aware's fallback) may fill that far with one coarse
            // value, which is also sane.
            if (side == 0 && m == Method::Plain) CHECK(out.px(W - 5, 0)[0] > out.px(5, 0)[0]);
        }
    }
}

TEST_CASE("radiances from 1e-6 to 1e6 in one picture", "[nconv]") {
    const int W = 256, H = 128;
    Picture full = full_picture(W, H, [](int x, int, float* c) {
        float v = x < W / 2 ? 1e-6f : 1e6f;
        c[0] = c[1] = c[2] = v;
    });
    Picture sparse = make_sparse(full, random_mask(W, H, 0.1, 7));
    for (Method m : kAll) {
        INFO(method_name(m));
        NconvReport rep;
        Picture out = run(sparse, m, nullptr, &rep);
        check_sane(sparse, out);
        if (m == Method::PushPull) continue; // OIIO's filter: range and finiteness only
        // Away from the step (8 widths) each side keeps its own radiance. The domain transform's
        // kernel is exponential, not Gaussian: its tail falls by 1e-12 only 20 widths out.
        const double widths =
            m == Method::DomainTransform || m == Method::DomainTransformLinear ? 24 : 8;
        int margin = static_cast<int>(std::ceil(widths * std::max(rep.sigma, 1.0))) + 8;
        size_t off = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (std::abs(x - W / 2) < margin) continue;
                double want = x < W / 2 ? 1e-6 : 1e6;
                off += std::fabs(out.px(x, y)[1] - want) > 1e-3 * want;
            }
        CHECK(off == 0);
    }
}

TEST_CASE("a constant picture reconstructs as that constant", "[nconv]") {
    Picture full =
        full_picture(150, 100, [](int, int, float* c) { c[0] = 0.25f, c[1] = 0.5f, c[2] = 1.0f; });
    Picture sparse = make_sparse(full, random_mask(150, 100, 0.05, 3));
    for (Method m : kAll) {
        INFO(method_name(m));
        Picture out = run(sparse, m);
        for (size_t i = 0; i < out.rgb.size(); i += 3) {
            REQUIRE(out.rgb[i] == Approx(0.25f).epsilon(1e-5));
            REQUIRE(out.rgb[i + 2] == Approx(1.0f).epsilon(1e-5));
        }
    }
}

TEST_CASE("the automatic width is the mean sample spacing", "[nconv]") {
    Picture full =
        full_picture(200, 100, [](int x, int, float* c) { c[0] = c[1] = c[2] = 0.01f * x; });
    Picture sparse = make_sparse(full, random_mask(200, 100, 0.04, 1));
    NconvReport rep;
    run(sparse, Method::Plain, nullptr, &rep);
    CHECK(rep.samples == 800);
    CHECK(rep.sigma == Approx(5.0)); // sqrt(20000 / 800)
    CHECK(mean_spacing(20000, 800) == Approx(5.0));
    // Dense random samples need no fallback level; a lone sample under a narrow Gaussian needs
    // several.
    CHECK(rep.levels == 1);
    std::vector<uint8_t> one(200 * 100, 0);
    one[5050] = 1;
    run(make_sparse(full, one), Method::Plain, nullptr, &rep, 2.0);
    CHECK(rep.levels >= 5);
}

TEST_CASE("the plain result is normalized convolution where certainty suffices", "[nconv]") {
    // Two samples, wide Gaussian: every unsampled pixel between them is a weighted mean with
    // weights from the same kernel, so it lies strictly between them and is symmetric.
    Picture full = full_picture(
        61, 21, [](int x, int, float* c) { c[0] = c[1] = c[2] = x < 30 ? 1.0f : 3.0f; });
    std::vector<uint8_t> mask(61 * 21, 0);
    mask[10 * 61 + 20] = mask[10 * 61 + 40] = 1;
    Picture out = run(make_sparse(full, mask), Method::Plain, nullptr, nullptr, 8.0);
    CHECK(out.px(30, 10)[0] == Approx(2.0f).epsilon(1e-5)); // the midpoint: equal weights
    CHECK(out.px(25, 10)[0] + out.px(35, 10)[0] == Approx(4.0f).epsilon(1e-5));
    CHECK(out.px(25, 10)[0] > 1.0f);
    CHECK(out.px(25, 10)[0] < 2.0f);
}

TEST_CASE("the log domain keeps a light's samples from bleeding", "[nconv]") {
    Picture full = full_picture(
        128, 64, [](int x, int, float* c) { c[0] = c[1] = c[2] = x < 64 ? 0.5f : 40.0f; });
    Picture sparse = make_sparse(full, random_mask(128, 64, 0.1, 5));
    NconvOptions lin, logd;
    lin.sigma = logd.sigma = 4.0;
    logd.log_domain = true;
    Picture a = reconstruct(sparse, lin), b = reconstruct(sparse, logd);
    check_sane(sparse, b);
    // Next to the step, the dim side is pulled up far less in the log domain.
    double ea = 0, eb = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 56; x < 64; ++x) {
            ea += std::fabs(a.px(x, y)[0] - 0.5f);
            eb += std::fabs(b.px(x, y)[0] - 0.5f);
        }
    CHECK(eb < 0.5 * ea);
}

namespace {

// The step picture of the leak tests: 1 left of x = 64, 100 from there on.
Picture step_picture(int w, int h) {
    return full_picture(w, h, [](int x, int, float* c) { c[0] = c[1] = c[2] = x < 64 ? 1.0f : 100.0f; });
}

// Pixels of a reconstruction of step_picture() further than rel (relative) from the step's value.
size_t step_leaks(const Picture& p, float rel) {
    size_t n = 0;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const float want = x < 64 ? 1.0f : 100.0f;
            n += std::fabs(p.px(x, y)[0] - want) > rel * want;
        }
    return n;
}

// An edge map (alone, no G-buffer) of value v on columns 63 and 64, whose pixels are all marked
// sampled in mask (as the quadtree traces every edge pixel).
GBuffer edge_columns(int w, int h, float v, std::vector<uint8_t>& mask) {
    GBuffer g;
    g.width = w;
    g.height = h;
    g.edges.assign(static_cast<size_t>(w) * h, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 63; x <= 64; ++x) {
            g.edges[static_cast<size_t>(y) * w + x] = v;
            mask[static_cast<size_t>(y) * w + x] = 1;
        }
    return g;
}

} // namespace

TEST_CASE("edge-aware reconstruction does not leak across an object boundary", "[nconv]") {
    const int W = 128, H = 64;
    Picture sparse = make_sparse(step_picture(W, H), random_mask(W, H, 0.1, 11));
    GBuffer g = flat_gbuffer(W, H, 64);
    Picture ea = run(sparse, Method::EdgeAware, &g), nc = run(sparse, Method::Plain);
    check_sane(sparse, ea);
    CHECK(step_leaks(ea, 1e-4f) == 0);
    CHECK(step_leaks(nc, 1e-4f) > 100); // plain normalized convolution smears the step
}

TEST_CASE("edge-aware with an edge map alone keeps the sides of an edge apart", "[nconv]") {
    // A step at x = 64 and an edge map marking the two columns beside it, every one of whose
    // pixels is a sample (as the quadtree traces every edge pixel).
    const int W = 128, H = 64;
    std::vector<uint8_t> mask = random_mask(W, H, 0.08, 21);
    GBuffer g = edge_columns(W, H, 0.8f, mask);
    Picture sparse = make_sparse(step_picture(W, H), mask);
    Picture ea = run(sparse, Method::EdgeAware, &g), nc = run(sparse, Method::Plain);
    check_sane(sparse, ea);
    CHECK(step_leaks(ea, 1e-3f) == 0);
    CHECK(step_leaks(nc, 1e-3f) > 100);
    // Below the threshold (-et) the same map is no edge at all: the step smears again.
    NconvOptions o;
    o.method = Method::EdgeAware;
    o.edge_threshold = 0.9;
    CHECK(step_leaks(reconstruct(sparse, o, &g), 1e-3f) > 100);
}

TEST_CASE("edge-aware: the first-order correction follows a slope up to an edge", "[nconv]") {
    // A ramp on the left of an edge at x = 64, a bright flat surface on the right; sparse
    // samples, every edge pixel sampled. Beside the edge the window holds samples on one side
    // only, so the zeroth-order estimate lags the ramp; the correction takes the slope out.
    const int W = 128, H = 64;
    Picture full = full_picture(W, H, [](int x, int, float* c) {
        c[0] = c[1] = c[2] = x < 64 ? 1.0f + 0.05f * static_cast<float>(x) : 50.0f;
    });
    std::vector<uint8_t> mask = random_mask(W, H, 0.04, 8);
    GBuffer g = edge_columns(W, H, 1.0f, mask);
    Picture sparse = make_sparse(full, mask);
    NconvOptions first, zeroth;
    first.method = zeroth.method = Method::EdgeAware;
    first.sigma = zeroth.sigma = 4.0;
    zeroth.first_order = false;
    Picture a = reconstruct(sparse, first, &g), b = reconstruct(sparse, zeroth, &g);
    check_sane(sparse, a);
    double ea = 0, eb = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 4; x < 60; ++x) {
            const float want = 1.0f + 0.05f * static_cast<float>(x);
            ea += std::fabs(a.px(x, y)[0] - want);
            eb += std::fabs(b.px(x, y)[0] - want);
        }
    INFO("first-order " << ea << ", zeroth-order " << eb);
    CHECK(ea < 0.7 * eb);
    // The bright side never leaks into the ramp.
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < 63; ++x) CHECK(a.px(x, y)[0] < 5.0f);
}

TEST_CASE("edge-aware: a surface with no samples inside its edges is still filled", "[nconv]") {
    const int W = 96, H = 64;
    Picture full = full_picture(W, H, [](int x, int y, float* c) {
        bool inside = x >= 40 && x < 56 && y >= 24 && y < 40;
        c[0] = c[1] = c[2] = inside ? 7.0f : 2.0f;
    });
    std::vector<uint8_t> mask = random_mask(W, H, 0.2, 2);
    GBuffer g = flat_gbuffer(W, H);
    for (int y = 24; y < 40; ++y)
        for (int x = 40; x < 56; ++x) {
            mask[static_cast<size_t>(y) * W + x] = 0; // nothing sampled on the small object
            g.id[static_cast<size_t>(y) * W + x] = 9.0f;
        }
    Picture sparse = make_sparse(full, mask);
    Picture out = run(sparse, Method::EdgeAware, &g);
    check_sane(sparse, out);
    // Outside the object, far from it, the edge keeps values exact.
    CHECK(out.px(5, 5)[0] == Approx(2.0f).epsilon(1e-5));
}

TEST_CASE("errors: no samples, not sparse, missing or mismatched G-buffer, bad method", "[nconv]") {
    Picture full = full_picture(20, 10, [](int, int, float* c) { c[0] = c[1] = c[2] = 1.0f; });
    NconvOptions o;
    CHECK_THROWS_WITH(reconstruct(full, o), "not a sparse sample picture");
    Picture none = make_sparse(full, std::vector<uint8_t>(200, 0));
    CHECK_THROWS_WITH(reconstruct(none, o), "no samples in the picture");
    Picture some = make_sparse(full, random_mask(20, 10, 0.2, 1));
    o.method = Method::EdgeAware;
    CHECK_THROWS_WITH(reconstruct(some, o), "the edge-aware method needs a G-buffer");
    GBuffer g = flat_gbuffer(21, 10);
    CHECK_THROWS_WITH(reconstruct(some, o, &g),
                      "G-buffer size 21x10 does not match the picture's 20x10");
    try {
        parse_method("bilinear");
        FAIL("no error");
    } catch (const rt::Error& e) {
        CHECK(e.kind() == rt::ErrorKind::User);
        CHECK(std::string(e.what()) == "unknown method \"bilinear\" (nc, vnc, ea, pp, dt or dt1)");
    }
    CHECK(parse_method("vnc") == Method::VariableScale);
}
