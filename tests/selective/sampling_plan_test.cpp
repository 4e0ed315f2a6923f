// sampling_plan_test.cpp: the quadtree over a guide and the sample positions in its leaves.
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/picture.h"
#include "selective/guide.h"
#include "selective/sampling_plan.h"
#include "test_guides.h"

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
using qsr_test::constant_guide;

namespace {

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
