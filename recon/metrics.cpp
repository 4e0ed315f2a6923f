// metrics.cpp: RMSE, relative RMSE, PSNR, SSIM, FLIP pooling and Yee (through OIIO).
#include "recon/metrics.h"

#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rt::recon {

double rmse(const std::vector<float>& t, const std::vector<float>& r) {
    double s = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
        double d = static_cast<double>(t[i]) - r[i];
        s += d * d;
    }
    return t.empty() ? 0.0 : std::sqrt(s / t.size());
}

double rel_rmse(const std::vector<float>& t, const std::vector<float>& r, double eps) {
    double s = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
        double d = static_cast<double>(t[i]) - r[i];
        s += d * d / (static_cast<double>(r[i]) * r[i] + eps);
    }
    return t.empty() ? 0.0 : std::sqrt(s / t.size());
}

double psnr(const std::vector<float>& t, const std::vector<float>& r, double peak) {
    double e = rmse(t, r);
    if (e == 0.0) return std::numeric_limits<double>::infinity();
    return 20.0 * std::log10(peak / e);
}

double ssim(const std::vector<float>& t, const std::vector<float>& r, int w, int h) {
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    int rad = 5;
    std::vector<double> win(2 * rad + 1);
    double ws = 0.0;
    for (int i = -rad; i <= rad; ++i)
        ws += win[static_cast<size_t>(i + rad)] = std::exp(-i * i / (2.0 * 1.5 * 1.5));
    for (double& v : win)
        v /= ws;
    auto one = [&](double mx, double my, double vx, double vy, double cxy) {
        return ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
    };
    double total = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
        auto at = [&](const std::vector<float>& v, int x, int y) {
            return static_cast<double>(v[3 * (static_cast<size_t>(y) * w + x) + ch]);
        };
        if (w < 2 * rad + 1 || h < 2 * rad + 1) {
            // One window, the whole picture, uniformly weighted.
            double mx = 0, my = 0, n = static_cast<double>(w) * h;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    mx += at(t, x, y), my += at(r, x, y);
            mx /= n;
            my /= n;
            double vx = 0, vy = 0, cxy = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    double a = at(t, x, y) - mx, b = at(r, x, y) - my;
                    vx += a * a, vy += b * b, cxy += a * b;
                }
            total += one(mx, my, vx / n, vy / n, cxy / n);
            continue;
        }
        // Separable weighted moments: horizontal pass over the 5 products, then vertical.
        const int vw = w - 2 * rad, vh = h - 2 * rad;
        std::vector<double> hsum(5 * static_cast<size_t>(vw) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < vw; ++x) {
                double m[5] = {0, 0, 0, 0, 0};
                for (int i = 0; i <= 2 * rad; ++i) {
                    double a = at(t, x + i, y), b = at(r, x + i, y),
                           g = win[static_cast<size_t>(i)];
                    m[0] += g * a, m[1] += g * b, m[2] += g * a * a, m[3] += g * b * b,
                        m[4] += g * a * b;
                }
                std::copy(m, m + 5, &hsum[5 * (static_cast<size_t>(y) * vw + x)]);
            }
        double sum = 0.0;
        for (int y = 0; y < vh; ++y)
            for (int x = 0; x < vw; ++x) {
                double m[5] = {0, 0, 0, 0, 0};
                for (int i = 0; i <= 2 * rad; ++i) {
                    const double* s = &hsum[5 * (static_cast<size_t>(y + i) * vw + x)];
                    for (int k = 0; k < 5; ++k)
                        m[k] += win[static_cast<size_t>(i)] * s[k];
                }
                sum += one(m[0], m[1], m[2] - m[0] * m[0], m[3] - m[1] * m[1], m[4] - m[0] * m[1]);
            }
        total += sum / (static_cast<double>(vw) * vh);
    }
    return total / 3.0;
}

std::vector<float> display_values(const Image& img, double exposure) {
    if (!img.hdr) return img.rgb;
    std::vector<float> d(img.rgb.size());
    const float m = static_cast<float>(std::pow(2.0, exposure));
    for (size_t i = 0; i < d.size(); ++i)
        d[i] = srgb_encode(std::min(1.0f, std::max(0.0f, img.rgb[i] * m)));
    return d;
}

long yee_failures(const Image& t, const Image& r, double luminance, double fov, int threads) {
    // Reference first, as `idiff -p reference test` passes them.
    return rt::yee_failures(r.width, r.height, r.rgb.data(), t.rgb.data(), luminance, fov, threads);
}

Metrics compare_images(const Image& t, const Image& r, const MetricOptions& o,
                       std::vector<float>* flip_map) {
    if (t.width != r.width || t.height != r.height)
        throw user_error("size " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                         " does not match the reference's " + std::to_string(r.width) + "x" +
                         std::to_string(r.height));
    if (t.hdr != r.hdr)
        throw user_error(std::string("a ") + (t.hdr ? "radiance (HDR)" : "display (LDR)") +
                         " picture against a " + (r.hdr ? "radiance (HDR)" : "display (LDR)") +
                         " reference");
    Metrics m;
    m.hdr = r.hdr;
    m.rmse = rmse(t.rgb, r.rgb);
    m.rel_rmse = rel_rmse(t.rgb, r.rgb, o.rel_epsilon);
    std::vector<float> dt = display_values(t, o.exposure), dr = display_values(r, o.exposure);
    m.psnr = psnr(dt, dr);
    m.ssim = ssim(dt, dr, r.width, r.height);
    std::vector<float> map;
    if (o.flip && r.hdr) {
        m.flip_hdr.start_exposure = m.flip_hdr.stop_exposure =
            std::numeric_limits<double>::quiet_NaN();
        map = flip_hdr(r.rgb.data(), t.rgb.data(), r.width, r.height, o.ppd, m.flip_hdr, o.threads);
    } else if (o.flip) {
        std::vector<float> lr(r.rgb.size()), lt(t.rgb.size());
        for (size_t i = 0; i < lr.size(); ++i)
            lr[i] = srgb_decode(r.rgb[i]), lt[i] = srgb_decode(t.rgb[i]);
        map = flip_ldr(lr.data(), lt.data(), r.width, r.height, o.ppd, o.threads);
    }
    double sum = 0.0;
    size_t above = 0;
    for (float v : map) {
        sum += v;
        above += v > o.flip_threshold;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.flip_mean = o.flip ? (map.empty() ? 0.0 : sum / map.size()) : nan;
    m.flip_share = o.flip ? (map.empty() ? 0.0 : static_cast<double>(above) / map.size()) : nan;
    m.yee_failures = o.yee ? yee_failures(t, r, o.yee_luminance, o.yee_fov, o.threads) : -1;
    m.yee_share =
        o.yee ? static_cast<double>(m.yee_failures) / (static_cast<double>(r.width) * r.height)
              : nan;
    if (flip_map) flip_map->swap(map);
    return m;
}

} // namespace rt::recon
