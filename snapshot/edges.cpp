// edges.cpp: Sobel on ln(luminance) and geometric boundaries from the G-buffer.
#include "snapshot/edges.h"

#include <algorithm>
#include <cmath>

namespace rt {
namespace snap {

std::vector<float> log_luminance_gradient(const Frame& f) {
    const int w = f.width, h = f.height;
    const size_t n = static_cast<size_t>(w) * h;
    std::vector<float> lum(n);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        // Radiance's bright(), in float: the Sobel threshold is a 10% step, far above rounding.
        float l =
            0.265f * f.color[3 * i] + 0.670f * f.color[3 * i + 1] + 0.065f * f.color[3 * i + 2];
        lum[i] = std::max(l, 0.f);
        sum += lum[i];
    }
    // ln(L + c) with c a tenth of the mean: relative steps count where the picture is bright, and
    // the smooth fall of light toward grazing angles (L -> 0) does not read as an edge.
    const float c = static_cast<float>(std::max(0.1 * sum / std::max<size_t>(n, 1), 1e-30));
    for (auto& l : lum)
        l = std::log(l + c);
    std::vector<float> g(n, 0.f);
    // Rows padded by one pixel on each side (edge pixels repeated), so the 3x3 stencil needs no
    // bounds checks.
    const int pw = w + 2;
    std::vector<float> pad(static_cast<size_t>(pw) * (h + 2));
    for (int y = -1; y <= h; ++y) {
        const float* src = &lum[static_cast<size_t>(std::max(0, std::min(h - 1, y))) * w];
        float* dst = &pad[static_cast<size_t>(y + 1) * pw];
        dst[0] = src[0];
        std::copy(src, src + w, dst + 1);
        dst[w + 1] = src[w - 1];
    }
    for (int y = 0; y < h; ++y) {
        const float* up = &pad[static_cast<size_t>(y) * pw + 1];
        const float* mid = up + pw;
        const float* dn = mid + pw;
        float* out = &g[static_cast<size_t>(y) * w];
        for (int x = 0; x < w; ++x) {
            // Row 0 is the top: "up" is y - 1.
            float gx =
                (up[x + 1] + 2 * mid[x + 1] + dn[x + 1]) - (up[x - 1] + 2 * mid[x - 1] + dn[x - 1]);
            float gy = (dn[x - 1] + 2 * dn[x] + dn[x + 1]) - (up[x - 1] + 2 * up[x] + up[x + 1]);
            out[x] = 0.25f * std::sqrt(gx * gx + gy * gy);
        }
    }
    return g;
}

std::vector<float> edge_map(const Frame& f, const EdgeOptions& opt) {
    const int w = f.width, h = f.height;
    const size_t n = static_cast<size_t>(w) * h;
    std::vector<float> e(n, 0.f);
    if (opt.luminance) {
        std::vector<float> g = log_luminance_gradient(f);
        for (size_t i = 0; i < n; ++i)
            e[i] = opt.threshold > 0 ? (g[i] >= opt.threshold ? 1.f : 0.f) : g[i];
    }
    if (opt.geometry) {
        // A pixel whose 3x3 neighbourhood (the Sobel footprint) holds another surface, or the
        // same surface turned more than 60 degrees away (a cup's rim, a cone's apex). The test
        // is symmetric, so each pair of neighbours is tested once (right, down-left, down,
        // down-right) and marks both.
        auto apart = [&](size_t i, size_t j) {
            if (f.id[i] != f.id[j]) return true;
            const float *a = &f.normal[3 * i], *b = &f.normal[3 * j];
            return f.id[i] != 0 && a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0.5f;
        };
        std::vector<unsigned char> mark(n, 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                size_t i = static_cast<size_t>(y) * w + x;
                if (x + 1 < w && apart(i, i + 1)) mark[i] = mark[i + 1] = 1;
                if (y + 1 == h) continue;
                size_t d = i + w;
                if (apart(i, d)) mark[i] = mark[d] = 1;
                if (x > 0 && apart(i, d - 1)) mark[i] = mark[d - 1] = 1;
                if (x + 1 < w && apart(i, d + 1)) mark[i] = mark[d + 1] = 1;
            }
        for (size_t i = 0; i < n; ++i)
            if (mark[i]) e[i] = std::max(e[i], 1.f);
    }
    return e;
}

} // namespace snap
} // namespace rt
