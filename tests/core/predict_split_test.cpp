// predict_split_test.cpp: the -ps plan's prediction test (FrameOptions::predict, qsrpict -Eb) on
// glowing squares seen in a parallel view: a linear gradient is interpolated with few rays and
// reproduced within the threshold, a step is refined to the pixel, a guide's edge still splits,
// and the picture does not depend on the thread count.
#include "rtrace_core/frame.h"
#include "rtrace_core/predict_split.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"
#include "core/render_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace rt;

namespace {

constexpr int kSize = 64;

// A 2 x 2 square glowing with radiance pattern(Px, Py), filling a 64 x 64 parallel view.
Scene square(const std::string& pattern) {
    return read_scene_text("void brightfunc pat\n2 '" + pattern +
                               "' .\n0\n0\n"
                               "pat glow lum\n0\n0\n4 1 1 1 0\n"
                               "lum polygon sq\n0\n0\n12 -1 -1 0  3 -1 0  3 3 0  -1 3 0\n",
                           "test.rad");
}

struct Render {
    std::vector<float> rgb;      // rows from the top
    std::vector<uint8_t> traced; // 1 where a ray was traced
    uint64_t rays = 0;
};

Render render(const Scene& scene, int ps, double pt, double predict, int threads = 1,
              std::function<bool(int, int, int, int)> split = {}) {
    View v = qsr_test::make_view("-vtl -vp 1 1 1 -vd 0 0 -1 -vu 0 1 0 -vh 2 -vv 2");
    Renderer ren(scene, RenderOptions{});
    FrameOptions fo;
    fo.xres = fo.yres = kSize;
    fo.pj = 0;
    fo.ps = ps;
    fo.pt = pt;
    fo.predict = predict;
    fo.threads = threads;
    fo.split = std::move(split);
    FrameRenderer fr(ren, v, fo);
    Render out;
    out.rgb.resize(3 * kSize * kSize);
    out.traced.resize(kSize * kSize);
    FrameRecord rec;
    rec.band = [&](int r0, int r1, const std::vector<uint8_t>& t, const std::vector<GridCell>&) {
        std::copy(t.begin(), t.begin() + (r1 - r0 + 1) * kSize, out.traced.begin() + r0 * kSize);
    };
    fr.record(&rec);
    fr.render(0, [&](int row, const float* rgb) { std::copy(rgb, rgb + 3 * kSize, &out.rgb[3 * row * kSize]); });
    out.rays = fr.pixels_traced();
    return out;
}

// The largest relative difference of any channel of any pixel.
double worst(const Render& a, const Render& b) {
    double w = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i)
        w = std::max(w, std::fabs(a.rgb[i] - b.rgb[i]) / std::max(1e-6, static_cast<double>(b.rgb[i])));
    return w;
}

} // namespace

TEST_CASE("predict_split: the bilinear prediction of a cell's corners") {
    const float c00[3] = {1, 1, 1}, c10[3] = {3, 3, 3}, c01[3] = {1, 1, 1}, c11[3] = {3, 3, 3};
    float p[3];
    bilinear_at(c00, c10, c01, c11, 0, 0, 8, 8, 4, 4, p);
    CHECK(p[0] == Approx(2));
    const float near[3] = {2.05f, 2.05f, 2.05f}, far[3] = {2.3f, 2, 2};
    CHECK_FALSE(mispredicted(c00, c10, c01, c11, 0, 0, 8, 8, 4, 4, near, .05));
    CHECK(mispredicted(c00, c10, c01, c11, 0, 0, 8, 8, 4, 4, far, .05));
}

TEST_CASE("predict_split: a linear gradient is interpolated with few rays, within the threshold") {
    const Scene s = square("1+Px");
    const Render full = render(s, 1, .05, 0);
    const Render plain = render(s, 8, .05, 0);
    const Render pred = render(s, 8, .05, .05);
    REQUIRE(full.rays == kSize * kSize);
    // The -pt test splits every 8-pixel cell of the gradient and most of their 4-pixel ones;
    // the prediction test stops after the first split.
    INFO("rays: -pt alone " << plain.rays << ", with the prediction test " << pred.rays);
    CHECK(plain.rays > 1200);
    CHECK(pred.rays < plain.rays / 3);
    CHECK(worst(pred, full) < .05);
    // Off, the plan is rpict's: the option changes nothing else.
    CHECK(render(s, 8, .05, 0).rgb == plain.rgb);
}

TEST_CASE("predict_split: a step is refined to the pixel") {
    const Scene s = square("if(Px-.93, 3, 1)*(1+.2*Py)");
    const Render full = render(s, 1, .05, 0);
    const Render pred = render(s, 8, .05, .05);
    CHECK(worst(pred, full) < .05);
    // Both columns beside the step (Px = .93 lies in column 29) are traced in every row.
    for (int r = 0; r < kSize; ++r) {
        INFO("row " << r);
        CHECK((pred.traced[r * kSize + 29] && pred.traced[r * kSize + 30]));
    }
}

TEST_CASE("predict_split: a guide's edge still splits the cells it crosses") {
    const Scene s = square("1+Px");
    // An edge down column 20, split down to single pixels as the corners mode does (min cell 1).
    auto edge = [](int xa, int ra, int xb, int rb) { return (xb - xa > 1 || rb - ra > 1) && xa <= 20 && 20 <= xb; };
    const Render guided = render(s, 8, .05, .05, 1, edge);
    const Render unguided = render(s, 8, .05, .05);
    int col = 0, col_unguided = 0;
    for (int r = 0; r < kSize; ++r) {
        col += guided.traced[r * kSize + 20];
        col_unguided += unguided.traced[r * kSize + 20];
    }
    CHECK(col == kSize);
    CHECK(col_unguided < kSize / 2);
    CHECK(guided.rays > unguided.rays);
}

TEST_CASE("predict_split: the picture does not depend on the thread count") {
    const Scene s = square("if(Px-.93, 3, 1)*(1+Px*Py)");
    const Render one = render(s, 4, .05, .05, 1), two = render(s, 4, .05, .05, 2);
    CHECK(one.rgb == two.rgb);
    CHECK(one.rays == two.rays);
}
