// plan_stream_test.cpp: plans made unit by unit from a guide read in bands (qsr::PlanStream) are
// the plans made whole (make_plan, crop_plan, choose_anchors), unit for unit and sample for
// sample, from any first unit; they hold a few units whatever the picture's height; and they
// trace to the same picture.
#include "render_setup.h"
#include "selective/plan_render.h"
#include "selective/plan_stream.h"
#include "selective/sparse_ambient.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <random>
#include <vector>

using qsr_test::constant_guide;

namespace {

// Pixel (x, row)'s interpolating cell in a unit, or a cell of -1s where it is traced.
rt::GridCell cell_at(const qsr::PlanUnit& u, int width, int x, int row) {
    const int32_t k = u.owner[static_cast<size_t>(row - u.row0) * width + x];
    return k < 0 ? rt::GridCell{-1, -1, -1, -1} : u.cells[static_cast<size_t>(k)];
}

// The two sources give the same units from `first` on.
void same_units(qsr::UnitSource& a, qsr::UnitSource& b, size_t first) {
    const qsr::Plan& p = a.plan();
    REQUIRE(a.units() == b.units());
    for (size_t u = 0; u <= a.units(); ++u) REQUIRE(a.unit_row(u) == b.unit_row(u));
    REQUIRE(a.has_first() == b.has_first());
    a.begin_pass(first);
    b.begin_pass(first);
    for (size_t u = first; u < a.units(); ++u) {
        INFO("unit " << u);
        const qsr::PlanUnit& x = a.unit(u);
        const qsr::PlanUnit& y = b.unit(u);
        REQUIRE(x.row0 == y.row0);
        REQUIRE(x.row1 == y.row1);
        REQUIRE(x.samples.size() == y.samples.size());
        for (size_t i = 0; i < x.samples.size(); ++i) {
            const rt::Sample &s = x.samples[i], &t = y.samples[i];
            REQUIRE((s.x == t.x && s.row == t.row && s.px == t.px && s.py == t.py && s.seed == t.seed));
            REQUIRE((!x.first.empty() && x.first[i]) == (!y.first.empty() && y.first[i]));
        }
        if (p.sparse()) REQUIRE(x.sampled == y.sampled);
        if (p.interpolated())
            for (int r = x.row0; r < x.row1; ++r)
                for (int c = 0; c < p.width; ++c) {
                    const rt::GridCell m = cell_at(x, p.width, c, r), n = cell_at(y, p.width, c, r);
                    REQUIRE((m.xa == n.xa && m.ra == n.ra && m.xb == n.xb && m.rb == n.rb));
                }
        a.release_below(u + 1);
        b.release_below(u + 1);
    }
}

} // namespace

TEST_CASE("a plan made as traced is the plan made whole, unit for unit", "[plan_stream]") {
    struct Size {
        int w, h;
    };
    struct Opts {
        qsr::Mode mode;
        int min_leaf, max_leaf, anchors;
        rt::TileRect tile;
    };
    const rt::TileRect none;
    for (const Size& sz : {Size{37, 29}, Size{64, 64}, Size{33, 17}, Size{5, 1}, Size{1, 9}, Size{40, 2}, Size{19, 5}})
        for (const Opts& op : {Opts{qsr::Mode::Quadtree, 1, 8, 0, none}, Opts{qsr::Mode::Quadtree, 1, 8, 16, none},
                               Opts{qsr::Mode::Quadtree, 1, 16, 7, none}, Opts{qsr::Mode::Quadtree, 2, 4, 10, none},
                               Opts{qsr::Mode::Quadtree, 1, 32, 3, none}, Opts{qsr::Mode::Quadtree, 1, 1, 1, none},
                               Opts{qsr::Mode::Quadtree, 1, 8, 16, rt::TileRect{3, 5, 20, 13}},
                               Opts{qsr::Mode::Adaptive, 1, 8, 0, none},
                               Opts{qsr::Mode::Adaptive, 1, 8, 0, rt::TileRect{0, 4, 30, 9}},
                               Opts{qsr::Mode::Full, 1, 8, 0, none},
                               Opts{qsr::Mode::Full, 1, 8, 0, rt::TileRect{2, 2, 4, 4}}}) {
            INFO(sz.w << "x" << sz.h << " mode " << qsr::mode_name(op.mode) << " -En " << op.min_leaf << " -Ex "
                      << op.max_leaf << " -Ea " << op.anchors << " tile " << op.tile.x0 << " " << op.tile.y0);
            const rt::Guide g = qsr_test::lined_guide(sz.w, sz.h, static_cast<uint32_t>(sz.w * 100 + sz.h));
            qsr::SelectiveOptions o;
            o.mode = op.mode;
            o.qt.min_leaf = op.min_leaf, o.qt.max_leaf = op.max_leaf;
            o.qt.threshold = 0.1;
            rt::TileRect tile = op.tile;
            if (!tile.empty()) tile.x1 = std::min(tile.x1, sz.w), tile.y1 = std::min(tile.y1, sz.h);
            if (!tile.empty() && tile.empty()) continue; // not in so small a picture
            qsr::Plan whole = qsr::make_plan(g, o, 0.67, 5);
            if (!tile.empty()) qsr::crop_plan(whole, tile);
            if (op.anchors > 0) qsr::choose_anchors(whole, op.anchors);
            qsr::WholeUnits a(whole);
            rt::GuideRows rows(g);
            qsr::PlanStream b(rows, o, 0.67, 5, tile);
            if (op.anchors > 0) b.set_anchors(op.anchors);
            REQUIRE(b.plan().samples == whole.samples);
            REQUIRE(b.plan().streamed);
            for (size_t first : {size_t{0}, a.units() / 2, a.units() - 1}) same_units(a, b, first);
        }
}

TEST_CASE("a plan made as traced holds a few units, whatever the picture's height", "[plan_stream]") {
    auto most = [](qsr::Mode mode, int h, int anchors) {
        const rt::Guide g = qsr_test::lined_guide(48, h, 9);
        qsr::SelectiveOptions o;
        o.mode = mode;
        rt::GuideRows rows(g);
        qsr::PlanStream s(rows, o, 0.67, 0, rt::TileRect());
        s.set_anchors(anchors);
        s.begin_pass(0);
        for (size_t u = 0; u < s.units(); ++u) {
            s.unit(u);
            s.release_below(u + 1); // as render_units does once a unit is written
        }
        return s.most_held();
    };
    for (qsr::Mode m : {qsr::Mode::Quadtree, qsr::Mode::Adaptive, qsr::Mode::Full}) {
        INFO(qsr::mode_name(m));
        const size_t small = most(m, 200, 16), tall = most(m, 4000, 16);
        REQUIRE(tall == small);
        REQUIRE(tall <= 3); // a unit, and the next ones its block or band of anchors reaches
    }
    REQUIRE(most(qsr::Mode::Quadtree, 4000, 40) <= 6); // anchors 40 rows apart: 5 units of 8 rows and one
}

TEST_CASE("a plan made as traced renders the picture of the plan made whole", "[plan_stream]") {
    const int W = 61, H = 45;
    const rt::Guide g = qsr_test::lined_guide(W, H, 11);
    for (qsr::Mode m : {qsr::Mode::Quadtree, qsr::Mode::Adaptive, qsr::Mode::Full}) {
        INFO(qsr::mode_name(m));
        qsr::SelectiveOptions o;
        o.mode = m;
        auto picture = [&](bool streamed, int first_row) {
            qsr_test::Setup s(W, H, rt::RenderOptions(), 2);
            std::vector<float> rgb(3 * static_cast<size_t>(W) * H, -1.0f);
            std::vector<uint8_t> sampled(static_cast<size_t>(W) * H, 2);
            auto emit = [&](int r, const float* row, const uint8_t* mask) {
                std::copy(row, row + 3 * W, &rgb[3 * static_cast<size_t>(r) * W]);
                if (mask) std::copy(mask, mask + W, &sampled[static_cast<size_t>(r) * W]);
            };
            const qsr::Plan whole = qsr::make_plan(g, o, 0.67, 0);
            rt::GuideRows rows(g);
            qsr::PlanStream stream(rows, o, 0.67, 0, rt::TileRect());
            if (streamed)
                qsr::render_units(*s.frame, stream, 2, first_row, emit, nullptr, nullptr);
            else
                qsr::render_plan(*s.frame, whole, 2, first_row, emit, nullptr, nullptr);
            return std::make_pair(rgb, sampled);
        };
        for (int first_row : {0, 21}) {
            const auto a = picture(false, first_row), b = picture(true, first_row);
            REQUIRE(a.first == b.first);
            REQUIRE(a.second == b.second);
            REQUIRE(std::count(b.first.begin(), b.first.end(), -1.0f) == 3 * W * first_row); // rows from first_row
        }
    }
}
