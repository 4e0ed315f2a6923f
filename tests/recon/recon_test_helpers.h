// recon_test_helpers.h: pictures for the reconstruction tests (nconv_test, domain_transform_test):
// a full picture from a function, and the checks every reconstruction must pass.
#pragma once
#include "rtrace_core/picture.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace rt::recon {

inline Picture full_picture(int w, int h, const std::function<void(int, int, float*)>& f) {
    Picture p;
    p.width = w;
    p.height = h;
    p.rows_read = h;
    p.rgb.resize(3 * static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            f(x, y, p.px(x, y));
    return p;
}

// Every pixel finite, within [lo, hi] per channel, and every sample returned exactly.
inline void check_sane(const Picture& sparse, const Picture& out) {
    REQUIRE(out.width == sparse.width);
    REQUIRE(out.height == sparse.height);
    REQUIRE(out.rgb.size() == sparse.rgb.size());
    CHECK(out.sampled.empty());
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {0, 0, 0};
    for (size_t i = 0; i < sparse.sampled.size(); ++i)
        if (sparse.sampled[i])
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], sparse.rgb[3 * i + k]);
                hi[k] = std::max(hi[k], sparse.rgb[3 * i + k]);
            }
    size_t bad = 0, moved = 0;
    for (size_t i = 0; i < sparse.sampled.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            float v = out.rgb[3 * i + k];
            bad += !std::isfinite(v) || v < lo[k] || v > hi[k];
            if (sparse.sampled[i]) moved += v != sparse.rgb[3 * i + k];
        }
    CHECK(bad == 0);
    CHECK(moved == 0);
}

} // namespace rt::recon
