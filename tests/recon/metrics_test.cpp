// metrics_test.cpp: each metric against values computed independently: ideal values for
// identical pictures, textbook values for known offsets and blurs, and the shared vectors in
// tests/data/metrics (FLIP from its authors' tool, Yee failures from OIIO's idiff -p).
#include "recon/flip.h"
#include "recon/image_io.h"
#include "recon/metrics.h"
#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

using namespace rt::recon;

namespace {

const double kPi = 3.14159265358979323846;

std::string metrics_dir() {
    return std::string(QSR_TEST_DATA) + "/metrics/";
}

Image constant(int w, int h, float r, float g, float b, bool hdr = false) {
    Image img;
    img.width = w;
    img.height = h;
    img.hdr = hdr;
    img.rgb.resize(3 * static_cast<size_t>(w) * h);
    for (size_t i = 0; i < img.rgb.size(); i += 3)
        img.rgb[i] = r, img.rgb[i + 1] = g, img.rgb[i + 2] = b;
    return img;
}

double mean(const std::vector<float>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// CIELAB L* of a grey of linear luminance y (textbook formula, D65 white).
double lstar(double y) {
    return y > 216.0 / 24389.0 ? 116.0 * std::cbrt(y) - 16.0 : y * 24389.0 / 27.0;
}

// FLIP's colour error of two uniform greys (no features in a uniform picture): HyAB reduces to
// |dL| (a* = b* = 0), raised to 0.7, mapped against cmax, the Hunt-adjusted HyAB distance of
// sRGB green and blue. Textbook Lab values: green (87.7347, -86.1827, 83.1793), blue
// (32.2970, 79.1875, -107.8602).
double flip_of_greys(double y1, double y2) {
    double gl = 87.7347, ga = -86.1827 * 0.01 * gl, gb = 83.1793 * 0.01 * gl;
    double bl = 32.2970, ba = 79.1875 * 0.01 * bl, bb = -107.8602 * 0.01 * bl;
    double cmax = std::pow(std::fabs(gl - bl) + std::hypot(ga - ba, gb - bb), 0.7);
    double pc = 0.4 * cmax;
    double d = std::pow(std::fabs(lstar(y1) - lstar(y2)), 0.7);
    return d < pc ? d * 0.95 / pc : 0.95 + (d - pc) / (cmax - pc) * 0.05;
}

} // namespace

TEST_CASE("identical pictures give the ideal values", "[metrics]") {
    Image a = constant(40, 30, 0.2f, 0.4f, 0.6f);
    for (size_t i = 0; i < a.rgb.size(); ++i)
        a.rgb[i] += 0.001f * (i % 17);
    MetricOptions o;
    o.threads = 2;
    std::vector<float> map;
    Metrics m = compare_images(a, a, o, &map);
    CHECK(m.rmse == 0.0);
    CHECK(m.rel_rmse == 0.0);
    CHECK(std::isinf(m.psnr));
    CHECK(m.ssim == Approx(1.0).epsilon(1e-12));
    CHECK(m.flip_mean == 0.0);
    CHECK(m.flip_share == 0.0);
    CHECK(m.yee_failures == 0);
    REQUIRE(map.size() == 40 * 30);
    CHECK(*std::max_element(map.begin(), map.end()) == 0.0f);
    Image h = a;
    h.hdr = true;
    Metrics mh = compare_images(h, h, o);
    CHECK(mh.flip_mean == 0.0);
    CHECK(mh.ssim == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("a constant offset gives RMSE = offset and PSNR = 20 log10(1 / offset)", "[metrics]") {
    Image r = constant(64, 48, 0.3f, 0.5f, 0.2f), t = constant(64, 48, 0.35f, 0.55f, 0.25f);
    CHECK(rmse(t.rgb, r.rgb) == Approx(0.05).epsilon(1e-6));
    CHECK(psnr(t.rgb, r.rgb) == Approx(20.0 * std::log10(1.0 / 0.05)).epsilon(1e-6));
    // Relative: mean of 0.05^2 / (r^2 + 0.01) over the three channels, rooted.
    double rel =
        std::sqrt((0.0025 / (0.09 + 0.01) + 0.0025 / (0.25 + 0.01) + 0.0025 / (0.04 + 0.01)) / 3);
    CHECK(rel_rmse(t.rgb, r.rgb, 0.01) == Approx(rel).epsilon(1e-5));
    // SSIM of two constant pictures is its luminance term (2 mx my + C1) / (mx^2 + my^2 + C1).
    auto term = [](double x, double y) { return (2 * x * y + 1e-4) / (x * x + y * y + 1e-4); };
    double want = (term(0.3, 0.35) + term(0.5, 0.55) + term(0.2, 0.25)) / 3;
    CHECK(ssim(t.rgb, r.rgb, 64, 48) == Approx(want).epsilon(1e-6));
    CHECK(ssim(t.rgb, r.rgb, 5, 8) == Approx(want).epsilon(1e-6)); // smaller than a window
}

TEST_CASE("a Gaussian blur of a sinusoid gives the textbook attenuation", "[metrics]") {
    // Blurring A sin(2 pi f x) with a Gaussian of sigma multiplies it by exp(-2 pi^2 sigma^2 f^2);
    // over whole periods the RMSE to the original is (1 - a) A / sqrt 2, and the SSIM structure
    // term is 1 (the two are proportional), so SSIM = contrast term only per window.
    const int W = 256, H = 16;
    const double f = 8.0 / W, A = 0.3, sigma = 3.0;
    const double att = std::exp(-2 * kPi * kPi * sigma * sigma * f * f);
    Image r = constant(W, H, 0, 0, 0), t = r;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int k = 0; k < 3; ++k) {
                double s = std::sin(2 * kPi * f * x);
                r.rgb[3 * (y * W + x) + k] = static_cast<float>(0.5 + A * s);
                t.rgb[3 * (y * W + x) + k] = static_cast<float>(0.5 + att * A * s);
            }
    CHECK(rmse(t.rgb, r.rgb) == Approx((1 - att) * A / std::sqrt(2.0)).epsilon(1e-5));
    double s = ssim(t.rgb, r.rgb, W, H);
    CHECK(s < 1.0);
    CHECK(s > 2 * att / (1 + att * att) - 0.05); // the global contrast term, roughly
}

TEST_CASE("FLIP of uniform greys is the colour term alone", "[metrics][flip]") {
    for (auto pair : {std::pair<float, float>{0.5f, 0.25f}, {0.0f, 1.0f}, {0.18f, 0.2f}}) {
        Image r = constant(48, 40, pair.first, pair.first, pair.first);
        Image t = constant(48, 40, pair.second, pair.second, pair.second);
        std::vector<float> map =
            flip_ldr(r.rgb.data(), t.rgb.data(), 48, 40, flip_default_ppd(), 2);
        INFO(pair.first << " vs " << pair.second);
        CHECK(mean(map) == Approx(flip_of_greys(pair.first, pair.second)).epsilon(1e-3));
        CHECK(*std::max_element(map.begin(), map.end()) ==
              Approx(*std::min_element(map.begin(), map.end())).epsilon(1e-5));
    }
    CHECK(flip_default_ppd() == Approx(67.0206).epsilon(1e-5));
}

TEST_CASE("FLIP grows with a feature that is missing", "[metrics][flip]") {
    // A thin bright line on grey, against the grey alone: the feature term raises the error on
    // the line above the colour term of the same pixels.
    const int W = 64, H = 64;
    Image r = constant(W, H, 0.2f, 0.2f, 0.2f), t = r;
    for (int y = 0; y < H; ++y)
        for (int k = 0; k < 3; ++k)
            r.rgb[3 * (y * W + 32) + k] = 0.9f;
    std::vector<float> map = flip_ldr(r.rgb.data(), t.rgb.data(), W, H, flip_default_ppd(), 2);
    CHECK(map[20 * W + 32] > 0.3f);
    CHECK(map[20 * W + 5] < map[20 * W + 32]);
}

TEST_CASE("FLIP and Yee reproduce the shared test vectors", "[metrics][vectors]") {
    Image ref = read_image(metrics_dir() + "ref.png");
    REQUIRE(!ref.hdr);
    MetricOptions o;
    o.threads = 2;
    struct Case {
        const char* file;
        double flip;
        long yee;
    };
    // tests/data/metrics/README.md: FLIP means of NVIDIA's tool (1.6), failures of idiff -p.
    for (Case c : {Case{"test.png", 0.019569, 975}, Case{"blur.png", 0.023733, 4779}}) {
        INFO(c.file);
        Image t = read_image(metrics_dir() + c.file);
        Metrics m = compare_images(t, ref, o);
        CHECK(std::fabs(m.flip_mean - c.flip) < 1e-3);
        CHECK(std::fabs(m.flip_mean - c.flip) < 1e-5); // and in fact to the printed digits
        CHECK(m.yee_failures == c.yee);
    }
}

TEST_CASE("HDR-FLIP reproduces the shared OpenEXR vectors", "[metrics][vectors][hdr]") {
    Image ref = read_image(metrics_dir() + "ref.exr");
    REQUIRE(ref.hdr);
    Image t = read_image(metrics_dir() + "test.exr");
    HdrFlipInfo info;
    info.start_exposure = info.stop_exposure = NAN;
    std::vector<float> map =
        flip_hdr(ref.rgb.data(), t.rgb.data(), ref.width, ref.height, flip_default_ppd(), info, 2);
    // README: exposures from -3.9602 to +4.3977 stops, 9 exposures; mean 0.033592.
    CHECK(info.start_exposure == Approx(-3.9602).margin(1e-4));
    CHECK(info.stop_exposure == Approx(4.3977).margin(1e-4));
    CHECK(info.exposures == 9);
    CHECK(std::fabs(mean(map) - 0.033592) < 1e-3);
    CHECK(std::fabs(mean(map) - 0.033592) < 1e-5);
}

TEST_CASE("HDR-FLIP of the blurred OpenEXR vector", "[metrics][vectors][hdr]") {
    Image ref = read_image(metrics_dir() + "ref.exr"), t = read_image(metrics_dir() + "blur.exr");
    MetricOptions o;
    o.threads = 2;
    std::vector<float> map;
    HdrFlipInfo info;
    info.start_exposure = info.stop_exposure = NAN;
    map =
        flip_hdr(ref.rgb.data(), t.rgb.data(), ref.width, ref.height, flip_default_ppd(), info, 2);
    CHECK(std::fabs(mean(map) - 0.067446) < 1e-3);
}

TEST_CASE("tone mapping for PSNR and SSIM, and mismatched inputs", "[metrics]") {
    Image h = constant(4, 4, 0.5f, 2.0f, 0.0f, true);
    std::vector<float> d = display_values(h, 0.0);
    CHECK(d[0] == Approx(rt::srgb_encode(0.5f)));
    CHECK(d[1] == Approx(1.0f)); // clamped
    CHECK(d[2] == 0.0f);
    CHECK(display_values(h, -1.0)[1] == Approx(1.0f));
    CHECK(display_values(h, -2.0)[1] == Approx(rt::srgb_encode(0.5f)));
    Image l = constant(4, 4, 0.5f, 0.5f, 0.5f);
    CHECK(display_values(l, 3.0) == l.rgb); // LDR values are shown as stored
    MetricOptions o;
    CHECK_THROWS_WITH(compare_images(constant(5, 4, 0, 0, 0), l, o),
                      "size 5x4 does not match the reference's 4x4");
    CHECK_THROWS_WITH(compare_images(h, l, o),
                      "a radiance (HDR) picture against a display (LDR) reference");
}

TEST_CASE("reading pictures: Radiance through rtrace_core, divided by EXPOSURE", "[metrics]") {
    Image a =
        read_image(std::string(QSR_TEST_DATA) + "/reference/cornell/cornell_128_ab1_converged.hdr");
    CHECK(a.hdr);
    CHECK(a.width == 128);
    try {
        read_image(std::string(QSR_TEST_DATA) + "/no-such-picture.png");
        FAIL("no error");
    } catch (const rt::Error& e) {
        CHECK(e.kind() == rt::ErrorKind::System);
    }
}
