// sampling_plan_test.cpp: the quadtree over a guide, srpict's adaptive plan, sample positions and
// guide reading (issue 6).
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "selective/guide.h"
#include "rtrace_core/picture.h"
#include "selective/sampling_plan.h"
#include "selective/adaptive_plan.h"
#include "selective/edge_count.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <unistd.h>

using rt::Guide;
using rt::Leaf;

namespace {

Guide constant_guide(int w, int h, float v) {
    Guide g;
    g.width = w, g.height = h;
    g.v.assign(static_cast<size_t>(w) * h, v);
    return g;
}

// The edge map snapshot makes (snapshot/edges.cpp): Sobel of ln(luminance), luminance clamped at
// 1e-3 of the mean, a step of s in ln(luminance) giving s; an edge where it reaches 0.1.
Guide sobel_guide(const rt::Picture& p) {
    const int w = p.width, h = p.height;
    const size_t n = static_cast<size_t>(w) * h;
    std::vector<double> lum(n);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        lum[i] = std::max(0.0, 0.265 * p.rgb[3 * i] + 0.670 * p.rgb[3 * i + 1] + 0.065 * p.rgb[3 * i + 2]);
        sum += lum[i];
    }
    const double floor = std::max(1e-3 * sum / n, 1e-30);
    for (auto& l : lum) l = std::log(std::max(l, floor));
    auto at = [&](int x, int y) {
        x = std::max(0, std::min(w - 1, x));
        y = std::max(0, std::min(h - 1, y));
        return lum[static_cast<size_t>(y) * w + x];
    };
    Guide g = constant_guide(w, h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double gx = at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                        2 * at(x - 1, y) - at(x - 1, y + 1);
            double gy = at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                        2 * at(x, y - 1) - at(x + 1, y - 1);
            g.v[static_cast<size_t>(y) * w + x] = static_cast<float>(0.25 * std::sqrt(gx * gx + gy * gy));
        }
    return g;
}

// Every pixel lies in exactly one leaf.
bool tiles_exactly(const std::vector<Leaf>& leaves, int w, int h) {
    std::vector<int> cover(static_cast<size_t>(w) * h, 0);
    for (const auto& l : leaves)
        for (int r = l.row; r < l.row + l.h; ++r)
            for (int x = l.x; x < l.x + l.w; ++x) {
                if (x < 0 || r < 0 || x >= w || r >= h) return false;
                ++cover[static_cast<size_t>(r) * w + x];
            }
    return std::all_of(cover.begin(), cover.end(), [](int c) { return c == 1; });
}

std::string temp_path(const std::string& name) {
    return "/tmp/qsr_plan_test_" + std::to_string(getpid()) + "_" + name;
}

} // namespace

TEST_CASE("an all-zero guide gives one sample per maximum-size leaf", "[sampling_plan]") {
    rt::QuadtreeOptions o;
    o.max_leaf = 16;
    auto leaves = rt::quadtree_leaves(constant_guide(512, 512, 0), o);
    REQUIRE(leaves.size() == 32 * 32);
    for (const auto& l : leaves) {
        REQUIRE(l.w == 16);
        REQUIRE(l.h == 16);
    }
    REQUIRE(tiles_exactly(leaves, 512, 512));
    // A size that is no multiple of the leaf: the last column and row of leaves are clipped.
    leaves = rt::quadtree_leaves(constant_guide(100, 70, 0), o);
    REQUIRE(leaves.size() == 7 * 5);
    REQUIRE(tiles_exactly(leaves, 100, 70));
    REQUIRE(leaves.back() == Leaf{96, 64, 4, 6});
    // Other maximum sizes.
    o.max_leaf = 32;
    REQUIRE(rt::quadtree_leaves(constant_guide(512, 512, 0), o).size() == 16 * 16);
}

TEST_CASE("an all-ones guide gives every pixel", "[sampling_plan]") {
    rt::QuadtreeOptions o;
    auto leaves = rt::quadtree_leaves(constant_guide(64, 48, 1), o);
    REQUIRE(leaves.size() == 64 * 48);
    REQUIRE(tiles_exactly(leaves, 64, 48));
    for (const auto& l : leaves) REQUIRE((l.w == 1 && l.h == 1));
    // The samples of one-pixel leaves are the pixels' own rays (FrameRenderer::pixel), computed
    // here independently: x + 0.5 + pj (0.5 - u), y + 0.5 + pj (0.5 - v), y counted from the bottom.
    const double pj = 0.67;
    for (const auto& l : leaves) {
        rt::Sample s = rt::leaf_sample(l, 48, pj, 7);
        const int y = 48 - 1 - l.row;
        const uint64_t seed = rt::pixel_seed(l.x, y, 7);
        rt::Rng jr(seed ^ 0xA5A5A5A5ull);
        const double jx = pj * (0.5 - jr.next()), jy = pj * (0.5 - jr.next());
        REQUIRE(s.seed == seed);
        REQUIRE(s.px == l.x + 0.5 + jx);
        REQUIRE(s.py == y + 0.5 + jy);
        REQUIRE((s.x == l.x && s.row == l.row));
    }
}

TEST_CASE("a single edge pixel gives a leaf of size 1 there", "[sampling_plan]") {
    Guide g = constant_guide(512, 512, 0);
    const int ex = 200, er = 333;
    g.v[static_cast<size_t>(er) * 512 + ex] = 1;
    rt::QuadtreeOptions o;
    o.max_leaf = 16;
    auto leaves = rt::quadtree_leaves(g, o);
    REQUIRE(tiles_exactly(leaves, 512, 512));
    REQUIRE(std::count(leaves.begin(), leaves.end(), Leaf{ex, er, 1, 1}) == 1);
    // Its tile splits four times (16, 8, 4, 2, 1): 1 + 4 x 3 leaves; the other 1023 tiles stay whole.
    REQUIRE(leaves.size() == 1023 + 13);
    int ones = 0;
    for (const auto& l : leaves) ones += l.w == 1;
    REQUIRE(ones == 4);
    // With a minimum leaf of 4 the edge pixel's leaf is the 4x4 square holding it.
    o.min_leaf = 4;
    leaves = rt::quadtree_leaves(g, o);
    REQUIRE(std::count(leaves.begin(), leaves.end(), Leaf{200, 332, 4, 4}) == 1);
    REQUIRE(leaves.size() == 1023 + 7);
}

TEST_CASE("the threshold is strict: a guide value equal to it is no edge", "[sampling_plan]") {
    rt::QuadtreeOptions o;
    o.threshold = 0.5;
    REQUIRE(rt::quadtree_leaves(constant_guide(32, 32, 0.5f), o).size() == 16); // 8x8 leaves
    REQUIRE(rt::quadtree_leaves(constant_guide(32, 32, 0.5001f), o).size() == 32 * 32);
}

TEST_CASE("sample positions lie inside their leaves", "[sampling_plan]") {
    std::mt19937 gen(5);
    std::uniform_real_distribution<float> u(0, 1);
    Guide g = constant_guide(301, 157, 0);
    for (auto& v : g.v) v = u(gen) < 0.02f ? 1.0f : 0.0f;
    rt::QuadtreeOptions o;
    o.max_leaf = 32;
    auto leaves = rt::quadtree_leaves(g, o);
    REQUIRE(tiles_exactly(leaves, 301, 157));
    std::set<std::pair<int, int>> pixels;
    for (double pj : {0.0, 0.67, 1.0, 3.0}) {
        pixels.clear();
        for (const auto& l : leaves) {
            rt::Sample s = rt::leaf_sample(l, g.height, pj, 11);
            const double yb0 = g.height - (l.row + l.h);
            REQUIRE(s.px >= l.x);
            REQUIRE(s.px <= l.x + l.w);
            REQUIRE(s.py >= yb0);
            REQUIRE(s.py <= yb0 + l.h);
            REQUIRE((s.x >= l.x && s.x < l.x + l.w && s.row >= l.row && s.row < l.row + l.h));
            // The pixel it lands in is the one that holds the point (y from the bottom).
            if (s.px < l.x + l.w && s.py < yb0 + l.h) {
                REQUIRE(s.x == static_cast<int>(std::floor(s.px)));
                REQUIRE(g.height - 1 - s.row == static_cast<int>(std::floor(s.py)));
            }
            if (pj == 0) {
                REQUIRE(s.px == Approx(l.x + 0.5 * l.w));
                REQUIRE(s.py == Approx(yb0 + 0.5 * l.h));
            }
            pixels.insert({s.x, s.row});
        }
        REQUIRE(pixels.size() == leaves.size()); // one sample per leaf, never two in a pixel
    }
}

TEST_CASE("the plan depends only on the guide and the options", "[sampling_plan]") {
    std::mt19937 gen(9);
    std::uniform_real_distribution<float> u(0, 1);
    Guide g = constant_guide(128, 96, 0);
    for (auto& v : g.v) v = u(gen) < 0.01f ? u(gen) : 0.0f;
    rt::QuadtreeOptions o;
    o.threshold = 0.3;
    auto a = rt::quadtree_leaves(g, o), b = rt::quadtree_leaves(g, o);
    REQUIRE(a == b);
    REQUIRE(rt::leaf_sample(a[5], 96, 0.67, 3).px == rt::leaf_sample(b[5], 96, 0.67, 3).px);
    // Another frame seed moves the jitter, not the leaves.
    REQUIRE(rt::leaf_sample(a[5], 96, 0.67, 3).px != rt::leaf_sample(a[5], 96, 0.67, 4).px);
}

TEST_CASE("leaf sizes are checked", "[sampling_plan]") {
    rt::QuadtreeOptions o;
    REQUIRE(rt::check(o).empty());
    o.max_leaf = 12;
    REQUIRE(rt::check(o) == "maximum leaf size 12 is not a power of two");
    o.max_leaf = 4, o.min_leaf = 8;
    REQUIRE(rt::check(o) == "maximum leaf size 4 is smaller than the minimum 8");
    o.min_leaf = 3;
    REQUIRE(rt::check(o) == "minimum leaf size 3 is not a power of two");
    REQUIRE_THROWS_AS(rt::quadtree_leaves(constant_guide(8, 8, 0), o), rt::Error);
}

TEST_CASE("edge counts over rectangles", "[sampling_plan]") {
    std::mt19937 gen(1);
    std::uniform_real_distribution<float> u(0, 1);
    Guide g = constant_guide(37, 23, 0);
    for (auto& v : g.v) v = u(gen);
    rt::EdgeCount ec(g, 0.7);
    std::uniform_int_distribution<int> X(-3, 40), R(-3, 26);
    for (int k = 0; k < 500; ++k) {
        int x0 = X(gen), x1 = X(gen), r0 = R(gen), r1 = R(gen);
        uint32_t n = 0;
        for (int r = std::max(r0, 0); r < std::min(r1, 23); ++r)
            for (int x = std::max(x0, 0); x < std::min(x1, 37); ++x) n += g.at(x, r) > 0.7f;
        REQUIRE(ec.count(x0, r0, x1, r1) == n);
    }
}

TEST_CASE("adaptive plan: corners of 4x4 blocks, interpolation where the guide is quiet", "[sampling_plan]") {
    SECTION("no edges: the block corners only") {
        auto p = rt::adaptive_plan(constant_guide(21, 10, 0), 0.1);
        // Columns 0 4 8 12 16 20, rows 0 4 8 9.
        REQUIRE(p.grid_rows == std::vector<int>{0, 4, 8, 9});
        REQUIRE(p.traced_count == 6 * 4);
        for (int r = 0; r < 10; ++r)
            for (int x = 0; x < 21; ++x) {
                const bool corner = x % 4 == 0 && (r % 4 == 0 || r == 9);
                const size_t i = static_cast<size_t>(r) * 21 + x;
                REQUIRE(static_cast<bool>(p.traced[i]) == corner);
                REQUIRE((p.owner[i] < 0) == corner);
            }
    }
    SECTION("all edges: every pixel") {
        auto p = rt::adaptive_plan(constant_guide(21, 10, 1), 0.1);
        REQUIRE(p.traced_count == 210);
        REQUIRE(p.cells.empty());
    }
    SECTION("one edge pixel: the quarters of its block that hold it, traced in full") {
        Guide g = constant_guide(16, 16, 0);
        g.v[6 * 16 + 5] = 1; // column 5, row 6: inside the block [4,8] x [4,8] only
        auto p = rt::adaptive_plan(g, 0.1);
        // Grid columns and rows 0 4 8 12 15; the block splits at column 6 and row 6, and the two
        // quarters holding (5, 6) split down to single pixels: columns 4-6, rows 4-8. The other
        // two quarters add only their shared midpoint (8, 6).
        uint64_t n = 0;
        for (int r = 0; r < 16; ++r)
            for (int x = 0; x < 16; ++x) {
                const bool grid = (x % 4 == 0 || x == 15) && (r % 4 == 0 || r == 15);
                const bool split = (x >= 4 && x <= 6 && r >= 4 && r <= 8) || (x == 8 && r == 6);
                INFO("pixel " << x << "," << r);
                REQUIRE(static_cast<bool>(p.traced[static_cast<size_t>(r) * 16 + x]) == (grid || split));
                n += grid || split;
            }
        REQUIRE(p.traced_count == n);
        REQUIRE(n == 25 + 14);
    }
    SECTION("every untraced pixel is interpolated from a cell that holds it, weights summing to 1") {
        std::mt19937 gen(3);
        std::uniform_real_distribution<float> u(0, 1);
        Guide g = constant_guide(53, 37, 0);
        for (auto& v : g.v) v = u(gen) < 0.03f ? 1.0f : 0.0f;
        auto p = rt::adaptive_plan(g, 0.5);
        for (int r = 0; r < 37; ++r)
            for (int x = 0; x < 53; ++x) {
                const size_t i = static_cast<size_t>(r) * 53 + x;
                if (p.traced[i]) continue;
                REQUIRE(p.owner[i] >= 0);
                const auto& c = p.cells[p.owner[i]];
                REQUIRE((x >= c.xa && x <= c.xb && r >= c.ra && r <= c.rb));
                for (int cr : {c.ra, c.rb})
                    for (int cx : {c.xa, c.xb}) REQUIRE(p.traced[static_cast<size_t>(cr) * 53 + cx]);
                // The cell holds no edge: the guide decided, not the samples.
                for (int rr = c.ra; rr <= c.rb; ++rr)
                    for (int xx = c.xa; xx <= c.xb; ++xx) REQUIRE(g.at(xx, rr) == 0.0f);
                double w[4];
                p.weights(c, x, r, w);
                REQUIRE(w[0] + w[1] + w[2] + w[3] == Approx(1.0));
            }
        // Every edge pixel is traced.
        for (int r = 0; r < 37; ++r)
            for (int x = 0; x < 53; ++x)
                if (g.at(x, r) > 0.5f) REQUIRE(p.traced[static_cast<size_t>(r) * 53 + x]);
    }
    SECTION("a picture one pixel wide") {
        auto p = rt::adaptive_plan(constant_guide(1, 9, 0), 0.1);
        REQUIRE(p.traced_count == 3); // rows 0 4 8
        REQUIRE(p.owner[2] >= 0);
    }
}

TEST_CASE("the Cornell box with a Sobel edge map samples 6-15% of pixels at the defaults", "[sampling_plan]") {
    rt::Picture ref = rt::read_picture_file(std::string(QSR_TEST_DATA) + "/reference/cornell/cornell_512_ab0_ps1.hdr");
    Guide g = sobel_guide(ref);
    rt::QuadtreeOptions o; // the defaults qsrpict uses
    auto leaves = rt::quadtree_leaves(g, o);
    const double fraction = static_cast<double>(leaves.size()) / (512.0 * 512.0);
    INFO("quadtree samples " << leaves.size() << " = " << 100 * fraction << "% of pixels");
    REQUIRE(fraction >= 0.06);
    REQUIRE(fraction <= 0.15);
    if (const char* out = std::getenv("QSR_WRITE_CORNELL_GUIDE")) // the guide, for experiments
        rt::write_image_file(out, g.width, g.height, 1, g.v, "sampling_plan_test");
}

TEST_CASE("guides in any format OIIO reads", "[guide]") {
    const int w = 8, h = 4;
    std::vector<float> ramp(static_cast<size_t>(w) * h);
    for (int i = 0; i < w * h; ++i) ramp[i] = static_cast<float>(i) / (w * h - 1);
    auto write = [&](const std::string& path, int nch, rt::PixelType type, float alpha) {
        std::vector<float> data(static_cast<size_t>(w) * h * nch);
        for (int i = 0; i < w * h; ++i)
            for (int c = 0; c < nch; ++c)
                data[static_cast<size_t>(i) * nch + c] =
                    (nch == 4 && c == 3) ? alpha : ramp[i] * ((nch == 1 || c == 1) ? 1.0f : 0.5f);
        rt::write_image_file(path, w, h, nch, data, "sampling_plan_test", type, nch == 4 ? 3 : -1);
    };
    struct Case {
        const char* name;
        int nch;
        rt::PixelType type;
        double tol;
    };
    // Written and read through OIIO (png, tif, exr, jpg-free) and here (pgm, ppm, pfm, hdr).
    for (const Case& c : {Case{"grey8.png", 1, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"rgba8.png", 4, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey16.tif", 1, rt::PixelType::UInt16, 0.5 / 65535},
                          Case{"rgb_half.exr", 3, rt::PixelType::Auto, 1e-3},
                          Case{"rgb_float.tif", 3, rt::PixelType::Float, 0.0},
                          Case{"grey.pgm", 1, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey16.pgm", 1, rt::PixelType::UInt16, 0.5 / 65535},
                          Case{"rgb.ppm", 3, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey.pfm", 1, rt::PixelType::Float, 0.0},
                          Case{"rgb.pfm", 3, rt::PixelType::Float, 0.0},
                          Case{"rgb.hdr", 3, rt::PixelType::Auto, 0.01}}) {
        INFO(c.name);
        const std::string path = temp_path(c.name);
        write(path, c.nch, c.type, 1.0f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.width == w);
        REQUIRE(g.height == h);
        // The largest colour channel, alpha left out (green carries the ramp, red and blue half).
        for (int i = 0; i < w * h; ++i) REQUIRE(std::fabs(g.v[i] - ramp[i]) <= c.tol * std::max(1.0f, ramp[i]) + 1e-6);
    }
    // ASCII PGM with a comment, and a PFM written big-endian, bottom row first.
    {
        const std::string path = temp_path("ascii.pgm");
        FILE* f = std::fopen(path.c_str(), "w");
        std::fprintf(f, "P2\n# a comment\n3 2\n10\n0 5 10\n10 0 2\n");
        std::fclose(f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.v == std::vector<float>{0.0f, 0.5f, 1.0f, 1.0f, 0.0f, 0.2f});
    }
    {
        const std::string path = temp_path("big.pfm");
        FILE* f = std::fopen(path.c_str(), "wb");
        std::fprintf(f, "Pf\n2 2\n1.0\n");
        const unsigned char rows[16] = {0x3f, 0x80, 0, 0, 0x40, 0, 0, 0,   // bottom row: 1 2
                                        0x40, 0x40, 0, 0, 0x40, 0x80, 0, 0}; // top row: 3 4
        std::fwrite(rows, 1, 16, f);
        std::fclose(f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.v == std::vector<float>{3.0f, 4.0f, 1.0f, 2.0f});
    }
    // A Radiance picture through our own reader, row 0 at the top.
    {
        rt::Picture p;
        p.width = w, p.height = h;
        p.rgb.assign(3 * w * h, 0.0f);
        p.px(3, 0)[1] = 1.0f;
        const std::string path = temp_path("guide.hdr");
        rt::write_picture_file(path, p);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.at(3, 0) == Approx(1.0).epsilon(0.01));
        REQUIRE(g.at(3, 1) == 0.0f);
    }
    REQUIRE_THROWS_AS(rt::read_guide(temp_path("missing.png")), rt::Error);
}

TEST_CASE("plan pictures never replace a file", "[guide]") {
    const std::string path = temp_path("quadtree.png");
    std::vector<float> px(16, 1.0f);
    rt::write_image_file(path, 4, 4, 1, px, "test");
    Guide g = rt::read_guide(path);
    REQUIRE(g.v == px);
    REQUIRE_THROWS_AS(rt::write_image_file(path, 4, 4, 1, std::vector<float>(16, 0.0f), "test"), rt::Error);
    REQUIRE(rt::read_guide(path).v == px);
    std::remove(path.c_str());
    REQUIRE_THROWS_AS(rt::check_image_name(temp_path("plan.unknown_format")), rt::Error);
    REQUIRE_NOTHROW(rt::check_image_name(temp_path("plan.png")));
}
