// trace_guide_test.cpp: the traced guide (qsrpict -Eg) on analytic scenes: edges exactly where
// two materials meet, where a sphere's outline crosses the grid, in a mirror and through glass;
// flat regions 0; the corner test's depth (slope allowed) and the light's breaks; threads; the
// ambient set aside.
#include "render_setup.h"
#include "rtrace_core/error.h"
#include "selective/trace_guide.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

// A parallel view of w x h world units at w x h pixels, looking along +y from y = 0: pixel
// column i sees world x = i + 0.5 - w/2, row r (from the top) z = h/2 - 0.5 - r.
struct Flat {
    rt::Scene scene;
    rt::View view;
    std::unique_ptr<rt::Renderer> ren;
    Flat(const std::string& text, int w, int h, const rt::RenderOptions& ro) {
        scene = rt::read_scene_text(text, "t.rad");
        rt::parse_view_string(view,
                              "-vtl -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh " + std::to_string(w) +
                                  " -vv " + std::to_string(h),
                              "test view");
        if (std::string err = view.setup(); !err.empty()) throw rt::user_error(err);
        ren = std::make_unique<rt::Renderer>(scene, ro);
    }
};

// Lit by -av alone: every diffuse surface of one colour has one radiance, so only what the rays
// hit can make an edge.
rt::RenderOptions ambient_lit() {
    rt::RenderOptions ro;
    ro.av = rt::Color(1, 1, 1);
    return ro;
}

// The guide of grid cells marked where `edge(xa, ra, xb, rb)` says, with value 1: a cell's
// pixels run up to the next cell's first column and row (the last cell's to the picture's end).
template <class F> rt::Guide expected(int w, int h, int step, F edge) {
    rt::Guide g;
    g.width = w, g.height = h;
    g.v.assign(static_cast<size_t>(w) * h, 0.0f);
    const std::vector<int> xs = qsr::grid_lines(w, step), ys = qsr::grid_lines(h, step);
    for (size_t j = 0; j + 1 < ys.size(); ++j)
        for (size_t i = 0; i + 1 < xs.size(); ++i)
            if (edge(xs[i], ys[j], xs[i + 1], ys[j + 1])) {
                const int x1 = i + 2 == xs.size() ? w - 1 : xs[i + 1] - 1,
                          r1 = j + 2 == ys.size() ? h - 1 : ys[j + 1] - 1;
                for (int r = ys[j]; r <= r1; ++r)
                    for (int x = xs[i]; x <= x1; ++x)
                        g.v[static_cast<size_t>(r) * w + x] = 1.0f;
            }
    return g;
}

size_t differing(const rt::Guide& a, const rt::Guide& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.v.size(); ++i)
        n += a.v[i] != b.v[i];
    return n;
}

const char* const kQuads = "void plastic left_grey 0 0 5 .5 .5 .5 0 0\n"
                           "void plastic right_grey 0 0 5 .5 .5 .5 0 0\n"
                           "left_grey polygon left 0 0 12 -40 10 -40 0 10 -40 0 10 40 -40 10 40\n"
                           "right_grey polygon right 0 0 12 0 10 -40 40 10 -40 40 10 40 0 10 40\n";

const char* const kBall = "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
                          "grey sphere ball 0 0 4 0 40 0 24.3\n"
                          "grey polygon wall 0 0 12 -80 70 -80 80 70 -80 80 70 80 -80 70 80\n";

// A mirror in a wall, reflecting a quad behind the view that covers x < 0 (the view's rays start
// in the plane y = 0 and never meet it themselves).
const char* const kMirror =
    "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
    "void mirror glass_mirror 0 0 3 .9 .9 .9\n"
    "grey polygon wall 0 0 12 -40 20 -40 40 20 -40 40 20 40 -40 20 40\n"
    "glass_mirror polygon m 0 0 12 -6.1 19 -6.1 6.1 19 -6.1 6.1 19 6.1 -6.1 19 6.1\n"
    "grey polygon behind 0 0 12 -40 -5 -40 0 -5 -40 0 -5 40 -40 -5 40\n";

// The two quads seen through a glass pane over the middle of the picture.
const std::string kPane = std::string(kQuads) +
                          "void glass clear 0 0 3 .96 .96 .96\n"
                          "clear polygon pane 0 0 12 -6.1 5 -6.1 6.1 5 -6.1 6.1 5 6.1 -6.1 5 6.1\n";

// Columns and rows 10..21 see world -6.1..6.1 (the mirror, the pane).
bool in_middle(int x, int r) {
    return x >= 10 && x <= 21 && r >= 10 && r <= 21;
}
bool some_in_middle(int xa, int ra, int xb, int rb) {
    return in_middle(xa, ra) || in_middle(xb, ra) || in_middle(xa, rb) || in_middle(xb, rb);
}
bool all_in_middle(int xa, int ra, int xb, int rb) {
    return in_middle(xa, ra) && in_middle(xb, ra) && in_middle(xa, rb) && in_middle(xb, rb);
}

} // namespace

TEST_CASE("grid lines are every step-th pixel and the last", "[trace_guide]") {
    REQUIRE(qsr::grid_lines(10, 4) == std::vector<int>{0, 4, 8, 9});
    REQUIRE(qsr::grid_lines(9, 4) == std::vector<int>{0, 4, 8});
    REQUIRE(qsr::grid_lines(3, 1) == std::vector<int>{0, 1, 2});
    REQUIRE(qsr::grid_lines(1, 4) == std::vector<int>{0});
}

TEST_CASE("two materials meeting at a column: the cells across it, and nothing else",
          "[trace_guide]") {
    Flat f(kQuads, 32, 32, ambient_lit());
    for (int step : {2, 4}) {
        qsr::TraceGuideOptions o;
        o.step = step;
        qsr::GuideGrid grid;
        const rt::Guide g = qsr::trace_guide(*f.ren, f.view, 32, 32, o, &grid);
        // The seam at x = 0 lies between columns 15 and 16: the cells from 16 - step to 15.
        const rt::Guide want =
            expected(32, 32, step, [&](int xa, int, int xb, int) { return xa < 16 && xb >= 16; });
        REQUIRE(differing(g, want) == 0);
        REQUIRE(grid.primary == grid.xs.size() * grid.ys.size());
        REQUIRE(grid.rays >= grid.primary);
    }
}

TEST_CASE("a sphere in front of a wall: the cells its outline crosses", "[trace_guide]") {
    Flat f(kBall, 64, 64, ambient_lit());
    auto on_ball = [](int x, int r) {
        const double wx = x + 0.5 - 32, wz = 31.5 - r;
        return wx * wx + wz * wz < 24.3 * 24.3;
    };
    auto crosses = [&](int xa, int ra, int xb, int rb) {
        const bool a = on_ball(xa, ra);
        return a != on_ball(xb, ra) || a != on_ball(xa, rb) || a != on_ball(xb, rb);
    };
    qsr::TraceGuideOptions o;
    o.step = 4;
    SECTION("the surfaces alone (no crease or depth test)") {
        o.crease_deg = 180;
        o.depth_tol = 1e30;
        const rt::Guide g = qsr::trace_guide(*f.ren, f.view, 64, 64, o);
        REQUIRE(differing(g, expected(64, 64, 4, crosses)) == 0);
    }
    SECTION(
        "with the defaults: also where the ball turns away, not on the wall or the ball's middle") {
        const rt::Guide g = qsr::trace_guide(*f.ren, f.view, 64, 64, o);
        const rt::Guide outline = expected(64, 64, 4, crosses);
        for (size_t i = 0; i < g.v.size(); ++i)
            if (outline.v[i] > 0) REQUIRE(g.v[i] == 1.0f);
        for (int r = 0; r < 64; ++r)
            for (int x = 0; x < 64; ++x) {
                const double wx = x + 0.5 - 32, wz = 31.5 - r;
                const double d = std::sqrt(wx * wx + wz * wz);
                // A cell's corners lie within 5.7 pixels of its pixels; within 14 pixels of the
                // middle they turn by under 17 degrees from corner to corner.
                if (d > 24.3 + 6 || d < 8) REQUIRE(g.at(x, r) == 0.0f);
            }
    }
}

TEST_CASE("a mirror and a glass pane: their outlines and where what they show changes",
          "[trace_guide]") {
    qsr::TraceGuideOptions o;
    o.step = 4;
    SECTION("a mirror") {
        Flat f(kMirror, 32, 32, ambient_lit());
        qsr::GuideGrid grid;
        const rt::Guide g = qsr::trace_guide(*f.ren, f.view, 32, 32, o, &grid);
        // Its outline, and inside it the cells across x = 0, where the quad it reflects ends.
        const rt::Guide want = expected(32, 32, 4, [&](int xa, int ra, int xb, int rb) {
            const bool all = all_in_middle(xa, ra, xb, rb);
            return (some_in_middle(xa, ra, xb, rb) && !all) || (all && xa < 16 && xb >= 16);
        });
        REQUIRE(differing(g, want) == 0);
        REQUIRE(g.at(17, 17) == 0.0f); // a cell inside it, right of the seam: nothing seen in it
        REQUIRE(g.at(13, 17) == 1.0f); // the seam
        // A look into the mirror is a ray of its own: one for each of its 9 grid points.
        REQUIRE(grid.rays >= grid.primary + 9);
    }
    SECTION("a glass pane") {
        Flat f(kPane, 32, 32, ambient_lit());
        const rt::Guide g = qsr::trace_guide(*f.ren, f.view, 32, 32, o);
        // The seam of the quads behind, through the pane and beside it, and the pane's outline.
        const rt::Guide want = expected(32, 32, 4, [&](int xa, int ra, int xb, int rb) {
            return (xa < 16 && xb >= 16) ||
                   (some_in_middle(xa, ra, xb, rb) && !all_in_middle(xa, ra, xb, rb));
        });
        REQUIRE(differing(g, want) == 0);
        REQUIRE(g.at(17, 17) == 0.0f);
    }
}

TEST_CASE("materials that need tracing", "[trace_guide]") {
    const rt::Scene s = rt::read_scene_text("void plastic matte 0 0 5 .5 .5 .5 0 0\n"
                                            "void plastic floor 0 0 5 .4 .3 .2 .03 .12\n"
                                            "void plastic gloss 0 0 5 .4 .3 .2 .04 0\n"
                                            "void metal chrome 0 0 5 .8 .8 .8 .95 0\n"
                                            "void metal brushed 0 0 5 .6 .6 .6 .7 .12\n"
                                            "void mirror m 0 0 3 .9 .9 .9\n"
                                            "void glass g 0 0 3 .9 .9 .9\n"
                                            "void dielectric d 0 0 5 .9 .9 .9 1.5 0\n"
                                            "void light l 0 0 3 10 10 10\n",
                                            "m.rad");
    auto traced = [&](const char* name) {
        for (const auto& m : s.materials)
            if (m->name == name) return qsr::needs_tracing(*m, 0.25);
        FAIL("no material " << name);
        return false;
    };
    REQUIRE_FALSE(traced("matte"));
    REQUIRE_FALSE(traced("floor")); // a little rough specularity: left to the contrast test
    REQUIRE(traced("gloss"));       // smooth: a mirror image in it
    REQUIRE(traced("chrome"));
    REQUIRE(traced("brushed"));
    REQUIRE_FALSE(traced("m")); // looked into instead
    REQUIRE_FALSE(traced("g"));
    REQUIRE(traced("d"));
    REQUIRE_FALSE(traced("l"));
}

TEST_CASE("one surface: depth off the tangent plane with slope allowed, creases", "[trace_guide]") {
    qsr::TraceGuideOptions o;
    auto on_plane = [](double x, double z_plane) {
        qsr::GuideSample s;
        s.surf = 0, s.mat = 0;
        s.org = rt::Vec3(0, 0, 1);
        s.dir = rt::normalized(rt::Vec3(x, 0, -1));
        s.t = (1 - z_plane) * std::sqrt(x * x + 1);
        s.point = s.org + s.dir * s.t;
        s.normal = rt::Vec3(0, 0, 1);
        s.seen_surf = s.surf, s.seen_mat = s.mat, s.seen_normal = s.normal;
        return s;
    };
    // z = 0 seen at a grazing angle: 20% apart in distance, on one plane.
    const qsr::GuideSample a = on_plane(10, 0), b = on_plane(12, 0);
    REQUIRE(b.t / a.t > 1.19);
    REQUIRE(qsr::one_surface(a, b, o));
    // The same ray meeting a parallel plane 2 units below (20% of the distance): a step; 0.3
    // below (3%) is within depth_tol.
    REQUIRE_FALSE(qsr::one_surface(a, on_plane(12, -2), o));
    REQUIRE(qsr::one_surface(a, on_plane(12, -0.3), o));
    // A normal turned by more than crease_deg.
    qsr::GuideSample e = a;
    e.normal = rt::normalized(rt::Vec3(0, 0.6, 0.8)); // 36.9 degrees
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
    o.crease_deg = 40;
    REQUIRE(qsr::one_surface(a, e, o));
    // Another surface or material, a miss, or a surface that needs tracing.
    e = a, e.surf = 1;
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
    e = a, e.mat = 1;
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
    e = qsr::GuideSample();
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
    REQUIRE(qsr::one_surface(e, e, o));
    e = a, e.traced = true;
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
    e = a, e.seen_surf = 5; // one mirror, showing another surface
    REQUIRE_FALSE(qsr::one_surface(a, e, o));
}

TEST_CASE("the light's breaks: a ramp is no edge, a step and a peak are, in their cells only",
          "[trace_guide]") {
    // One plane seen straight on: a grid of 9 x 2 points over 33 x 5 pixels, light varying
    // along the rows only.
    auto grid = [](const std::vector<float>& light) {
        qsr::GuideGrid g;
        g.width = 33, g.height = 5;
        g.xs = qsr::grid_lines(33, 4), g.ys = qsr::grid_lines(5, 4);
        for (size_t j = 0; j < g.ys.size(); ++j)
            for (size_t i = 0; i < g.xs.size(); ++i) {
                qsr::GuideSample s;
                s.surf = 0, s.mat = 0;
                s.org = rt::Vec3(g.xs[i], g.ys[j], 10);
                s.dir = rt::Vec3(0, 0, -1);
                s.t = 10;
                s.point = rt::Vec3(g.xs[i], g.ys[j], 0);
                s.normal = rt::Vec3(0, 0, 1);
                s.seen_surf = s.surf, s.seen_mat = s.mat, s.seen_normal = s.normal;
                s.rgb[0] = s.rgb[1] = s.rgb[2] = light[i];
                g.s.push_back(s);
            }
        return g;
    };
    auto mean_c =
        [](const std::vector<float>& light) { // a tenth of the mean (grey: luminance = value)
            double sum = 0;
            for (float v : light)
                sum += v;
            return 0.1 * sum / light.size();
        };
    const qsr::TraceGuideOptions o;
    auto value_at = [](const rt::Guide& g, int x) {
        for (int r = 1; r < 5; ++r)
            REQUIRE(g.at(x, r) == g.at(x, 0));
        return g.at(x, 0);
    };
    SECTION("a ramp: interpolated exactly") {
        const rt::Guide g =
            qsr::guide_from_grid(grid({1, 1.1f, 1.2f, 1.3f, 1.4f, 1.5f, 1.6f, 1.7f, 1.8f}), o);
        for (int x = 0; x < 33; ++x)
            REQUIRE(value_at(g, x) == 0.0f);
    }
    SECTION("a step between columns 16 and 20: that cell, relative to its level") {
        const std::vector<float> light{1, 1, 1, 1, 1, 1.5f, 1.5f, 1.5f, 1.5f};
        const rt::Guide g = qsr::guide_from_grid(grid(light), o);
        for (int x = 0; x < 33; ++x)
            REQUIRE(value_at(g, x) ==
                    (x >= 16 && x < 20 ? Approx(0.5 / (1.25 + mean_c(light))) : Approx(0)));
    }
    SECTION("a peak at column 16: the cells on each side") {
        const std::vector<float> light{1, 1, 1, 1, 2, 1, 1, 1, 1};
        const rt::Guide g = qsr::guide_from_grid(grid(light), o);
        for (int x = 0; x < 33; ++x)
            REQUIRE(value_at(g, x) ==
                    (x >= 12 && x < 20 ? Approx(1 / (1.5 + mean_c(light))) : Approx(0)));
    }
}

TEST_CASE("the traced guide is the same for any thread count, and -ab 1 gives the -ab 0 guide",
          "[trace_guide]") {
    rt::RenderOptions ro;
    qsr_test::Setup s0(61, 45, ro);
    qsr::TraceGuideOptions o;
    o.step = 2;
    o.threads = 1;
    const rt::Guide g1 = qsr::trace_guide(*s0.ren, s0.view, 61, 45, o);
    o.threads = 3;
    const rt::Guide g3 = qsr::trace_guide(*s0.ren, s0.view, 61, 45, o);
    REQUIRE(differing(g1, g3) == 0);
    // The room's two walls (bright and dark) meet in the middle: there is an edge, and 0 too.
    size_t edges = 0, zeros = 0;
    for (float v : g1.v)
        edges += v > 0.1f, zeros += v == 0.0f; // smooth shading: under min_step
    REQUIRE(edges > 0);
    REQUIRE(zeros > 0);
    ro.ab = 1;
    qsr_test::Setup s1(61, 45, ro);
    const rt::Guide gab = qsr::trace_guide(*s1.ren, s1.view, 61, 45, o);
    REQUIRE(differing(g1, gab) == 0);
    REQUIRE(s1.ren->ambient().records() == 0); // the cache put back, untouched
}

TEST_CASE("the traced guide made in bands through a temporary file is trace_guide's, bit for bit",
          "[trace_guide]") {
    // The light's breaks need the whole grid's mean luminance and the grid rows beside each cell
    // row: a picture tall enough for several bands of grid rows, odd sizes, every step.
    rt::RenderOptions ro;
    for (auto [w, h] : {std::pair<int, int>{61, 301}, {1, 40}, {40, 1}, {7, 9}}) {
        qsr_test::Setup s(w, h, ro);
        for (int step : {1, 3, 4}) {
            for (int threads : {1, 3}) {
                INFO(w << "x" << h << " step " << step << " threads " << threads);
                qsr::TraceGuideOptions o;
                o.step = step;
                o.threads = threads;
                qsr::GuideGrid grid;
                const rt::Guide whole = qsr::trace_guide(*s.ren, s.view, w, h, o, &grid);
                qsr::TracedGuide t = qsr::trace_guide_rows(*s.ren, s.view, w, h, o);
                REQUIRE(t.rows->width() == w);
                REQUIRE(t.rows->height() == h);
                REQUIRE(t.primary == grid.primary);
                REQUIRE(t.rays == grid.rays);
                std::vector<float> v(static_cast<size_t>(w) * h);
                t.rows->read(0, h, v.data());
                REQUIRE(std::memcmp(v.data(), whole.v.data(), v.size() * sizeof(float)) == 0);
            }
        }
    }
}
