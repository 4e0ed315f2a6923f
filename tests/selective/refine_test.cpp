// refine_test.cpp: -Ed: the quadtree split where neighbouring samples differ, until none does.
#include "render_setup.h"
#include "selective/plan_render.h"
#include "selective/refine.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <vector>

using qsr_test::constant_guide;

namespace {

const int W = 64, H = 32;

// The refined tree's promise: no leaf above min_leaf has a neighbour whose sample differs by
// more than `contrast`; and the leaves still tile the picture.
void check_refined(const qsr::Plan& p, double contrast, int min_leaf) {
    std::vector<int32_t> owner(static_cast<size_t>(W) * H, -1);
    std::vector<size_t> at(p.leaves.size());
    for (size_t i = 0; i < p.leaves.size(); ++i) {
        const rt::Leaf& l = p.leaves[i];
        for (int r = l.row; r < l.row + l.h; ++r)
            for (int x = l.x; x < l.x + l.w; ++x) {
                REQUIRE(owner[static_cast<size_t>(r) * W + x] == -1);
                owner[static_cast<size_t>(r) * W + x] = static_cast<int32_t>(i);
                if (p.sampled[static_cast<size_t>(r) * W + x]) at[i] = static_cast<size_t>(r) * W + x;
            }
    }
    for (int32_t k : owner) REQUIRE(k >= 0);
    auto rgb = [&](size_t i) { return &p.traced_rgb[3 * at[i]]; };
    for (size_t i = 0; i < p.leaves.size(); ++i) {
        const rt::Leaf& l = p.leaves[i];
        if (std::max(l.w, l.h) <= min_leaf) continue;
        auto check = [&](int x, int r) {
            if (x < 0 || r < 0 || x >= W || r >= H) return;
            const size_t j = static_cast<size_t>(owner[static_cast<size_t>(r) * W + x]);
            if (j != i) REQUIRE_FALSE(rt::bigdiff(rgb(i), rgb(j), contrast));
        };
        for (int x = l.x; x < l.x + l.w; ++x) check(x, l.row - 1), check(x, l.row + l.h);
        for (int r = l.row; r < l.row + l.h; ++r) check(l.x - 1, r), check(l.x + l.w, r);
    }
}

qsr::Plan refined(int threads, double contrast, int min_leaf) {
    qsr_test::Setup s(W, H, {}, threads);
    qsr::SelectiveOptions o;
    qsr::Plan p = qsr::make_plan(constant_guide(W, H, 0), o, 0.67, 0); // blind to the walls' edge
    qsr::refine_plan(*s.frame, p, contrast, min_leaf, 0.67, 0, threads);
    return p;
}

} // namespace

TEST_CASE("refinement splits the leaves along an edge the guide missed", "[refine]") {
    const qsr::Plan p = refined(2, 0.3, 1);
    REQUIRE(p.refine_passes >= 3); // 8 -> 4 -> 2 -> 1 along the edge
    REQUIRE(p.refined_samples > 0);
    REQUIRE(p.samples == 32 + p.refined_samples);
    REQUIRE(p.leaves.size() > 32);
    check_refined(p, 0.3, 1);
    // The leaves of one pixel lie along the edge (the walls meet at x = 0, the picture's middle).
    for (const rt::Leaf& l : p.leaves)
        if (l.w == 1) REQUIRE(std::abs(l.x - W / 2) <= 8);
    // A stop at 2 pixels keeps its larger leaves.
    const qsr::Plan q = refined(2, 0.3, 2);
    check_refined(q, 0.3, 2);
    for (const rt::Leaf& l : q.leaves) REQUIRE(std::max(l.w, l.h) >= 2);
}

TEST_CASE("refinement: the same tree and values on any number of threads", "[refine]") {
    const qsr::Plan a = refined(1, 0.3, 1), b = refined(3, 0.3, 1);
    REQUIRE(a.leaves == b.leaves);
    REQUIRE(a.sampled == b.sampled);
    REQUIRE(a.traced_rgb == b.traced_rgb);
}

TEST_CASE("with no contrast reached the plan is traced as it is, and emitted from its values", "[refine]") {
    qsr_test::Setup s(W, H);
    qsr::SelectiveOptions o;
    qsr::Plan p = qsr::make_plan(constant_guide(W, H, 0), o, 0.67, 0);
    const qsr::Plan plain = p;
    qsr::refine_plan(*s.frame, p, 1e9, 1, 0.67, 0, 2);
    REQUIRE(p.refine_passes == 0);
    REQUIRE(p.refined_samples == 0);
    REQUIRE(p.leaves == plain.leaves);
    // render_plan of the untouched plan traces the same values refine_plan kept.
    qsr_test::Setup t(W, H);
    std::vector<float> rgb(3 * static_cast<size_t>(W) * H), again(rgb.size());
    qsr::render_plan(*t.frame, plain, 2, 0, [&](int r, const float* row, const uint8_t*) {
        std::copy(row, row + 3 * W, &rgb[3 * static_cast<size_t>(r) * W]);
    }, nullptr, nullptr);
    REQUIRE(rgb == p.traced_rgb);
    qsr::render_plan(*t.frame, p, 2, 0, [&](int r, const float* row, const uint8_t*) {
        std::copy(row, row + 3 * W, &again[3 * static_cast<size_t>(r) * W]);
    }, nullptr, nullptr);
    REQUIRE(again == rgb);
}
