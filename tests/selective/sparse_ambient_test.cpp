// sparse_ambient_test.cpp: ambient anchors for sparse samples: which samples anchor, and the
// ambient calculation put in place for a render.
#include "render_setup.h"
#include "selective/plan_render.h"
#include "selective/sparse_ambient.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

using qsr_test::constant_guide;

namespace {

// The anchors of a plan, by spacing x spacing block: (block) -> the sample chosen.
std::map<int, rt::Sample> anchors_of(const qsr::Plan& p, int spacing) {
    std::map<int, rt::Sample> a;
    const int cw = (p.width + spacing - 1) / spacing;
    for (size_t u = 0; u < p.unit_samples.size(); ++u)
        for (size_t i = 0; i < p.unit_samples[u].size(); ++i)
            if (p.unit_first[u][i]) {
                const rt::Sample& s = p.unit_samples[u][i];
                const int block = (s.row / spacing) * cw + s.x / spacing;
                REQUIRE(a.count(block) == 0); // one per block
                a[block] = s;
            }
    return a;
}

// The side of the leaf that holds pixel (x, row).
int leaf_side(const qsr::Plan& p, int x, int row) {
    for (const rt::Leaf& l : p.leaves)
        if (x >= l.x && x < l.x + l.w && row >= l.row && row < l.row + l.h) return std::max(l.w, l.h);
    return 0;
}

} // namespace

TEST_CASE("anchors: in each block the sample of its largest leaf, the first among equals", "[sparse_ambient]") {
    rt::Guide g = constant_guide(64, 40, 0);
    for (int r = 16; r < 24; ++r) g.v[static_cast<size_t>(r) * 64 + 21] = 1; // a line in block (1, 1)
    qsr::SelectiveOptions o;
    qsr::Plan p = qsr::make_plan(g, o, 0.67, 3);
    qsr::choose_anchors(p, 16);
    const auto a = anchors_of(p, 16);
    REQUIRE(a.size() == 4 * 3); // every block holds a sample
    REQUIRE(p.first_samples == a.size());
    for (const auto& [block, s] : a) {
        const int bx = block % 4, by = block / 4;
        int largest = 0;
        for (const rt::Leaf& l : p.leaves) {
            const rt::Sample ls = rt::leaf_sample(l, g.height, 0.67, 3);
            if (ls.x / 16 == bx && ls.row / 16 == by) largest = std::max(largest, std::max(l.w, l.h));
        }
        REQUIRE(leaf_side(p, s.x, s.row) == largest);
    }
    // Around the line the leaves are small, but block (1, 1) still has 8 x 8 leaves: one anchors.
    REQUIRE(leaf_side(p, a.at(5).x, a.at(5).row) == 8);

    qsr::choose_anchors(p, 0); // none
    REQUIRE(p.unit_first.empty());
    REQUIRE(p.first_samples == 0);
    o.mode = qsr::Mode::Full;
    qsr::Plan full = qsr::make_plan(g, o, 0.67, 3);
    qsr::choose_anchors(full, 16); // the quadtree's only
    REQUIRE(full.first_samples == 0);
}

TEST_CASE("the ambient calculation for a render: the renderer's own, timed, anchored", "[sparse_ambient]") {
    rt::RenderOptions ro;
    ro.ab = 1;
    REQUIRE(qsr::SparseAmbient::applies(ro));
    ro.aa = 0;
    REQUIRE_FALSE(qsr::SparseAmbient::applies(ro));
    ro.aa = 0.2;
    ro.ab = 0;
    REQUIRE_FALSE(qsr::SparseAmbient::applies(ro));
    ro.ab = 1;

    qsr_test::Setup a(32, 24, ro);
    const rt::Ambient* own = &a.ren->ambient();
    qsr::AmbientChain none = qsr::install_ambient(*a.ren, nullptr, 16, false);
    REQUIRE(&a.ren->ambient() == own); // nothing asked: nothing changed
    REQUIRE(none.hook == nullptr);
    REQUIRE(none.timer == nullptr);

    qsr::AmbientChain timed = qsr::install_ambient(*a.ren, nullptr, 16, true);
    REQUIRE(timed.hook == nullptr);
    REQUIRE(timed.timer == dynamic_cast<const qsr::TimedAmbient*>(&a.ren->ambient()));
    REQUIRE(timed.timer != nullptr);

    qsr_test::Setup b(32, 24, ro);
    qsr::SelectiveOptions o;
    qsr::Plan p = qsr::make_plan(constant_guide(32, 24, 0), o, 0.67, 0);
    qsr::AmbientChain anchored = qsr::install_ambient(*b.ren, &p, 16, false);
    REQUIRE(p.first_samples == 2 * 2);
    REQUIRE(anchored.timer == nullptr);
    REQUIRE(anchored.hook == dynamic_cast<qsr::SparseAmbient*>(&b.ren->ambient()));
    REQUIRE(anchored.hook != nullptr);
}

TEST_CASE("sparse samples take their indirect light from records or anchors", "[sparse_ambient]") {
    rt::RenderOptions ro;
    ro.ab = 1;
    ro.ad = 64;
    ro.as = 0;
    qsr_test::Setup s(48, 32, ro);
    qsr::SelectiveOptions o;
    qsr::Plan p = qsr::make_plan(constant_guide(48, 32, 0), o, 0.67, 0); // 24 leaves of 8 x 8
    qsr::AmbientChain chain = qsr::install_ambient(*s.ren, &p, 16, false);
    REQUIRE(p.first_samples == 3 * 2);
    uint64_t rows = 0;
    qsr::render_plan(*s.frame, p, 2, 0, [&](int, const float*, const uint8_t*) { ++rows; }, nullptr, nullptr,
                     chain.hook);
    REQUIRE(rows == 32);
    // Every sample hits the room's walls: the anchors computed their own, and the others took a
    // record's value, the anchors' fit, or computed one (one count each).
    const std::string rep = s.ren->ambient().report();
    unsigned long long anchors = 0, exact = 0, interp = 0, own = 0;
    const size_t at = rep.find("; sparse samples (-Ea 16): ");
    REQUIRE(at != std::string::npos);
    REQUIRE(std::sscanf(rep.c_str() + at, "; sparse samples (-Ea 16): %llu anchor values, then %llu from records, "
                        "%llu interpolated from anchors, %llu computed", &anchors, &exact, &interp, &own) == 4);
    REQUIRE(anchors == p.first_samples);
    REQUIRE(exact + interp + own == p.samples - p.first_samples);
}
