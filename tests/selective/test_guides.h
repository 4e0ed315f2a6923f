// test_guides.h: guides and file names for the selective tests.
#pragma once
#include "selective/guide.h"

#include <cstdint>
#include <random>
#include <string>
#include <unistd.h>

namespace qsr_test {

inline rt::Guide constant_guide(int w, int h, float v) {
    rt::Guide g;
    g.width = w, g.height = h;
    g.v.assign(static_cast<size_t>(w) * h, v);
    return g;
}

// A guide with lines, a post and specks: quadtree leaves of every size, blocks split to every depth.
inline rt::Guide lined_guide(int w, int h, uint32_t seed) {
    rt::Guide g = constant_guide(w, h, 0);
    std::mt19937 gen(seed);
    std::uniform_real_distribution<float> u(0, 1);
    for (int r = 0; r < h; ++r)
        for (int x = 0; x < w; ++x) {
            const bool line = (x * 7 + r * 3) % 41 == 0 || (r > h / 3 && r < h / 2 && x == w / 3);
            g.v[static_cast<size_t>(r) * w + x] = line || u(gen) < 0.01f ? u(gen) * 0.5f + 0.2f : 0.0f;
        }
    return g;
}

// A file's bytes with every "YYYY:MM:DD hh:mm:ss" (the DateTime OpenImageIO puts in TIFF and
// EXR files as they are written) made "0000:00:00 00:00:00", so that files written in different
// seconds compare.
inline std::string without_dates(std::string s) {
    const char* pat = "dddd:dd:dd dd:dd:dd";
    const size_t n = 19;
    for (size_t i = 0; i + n <= s.size(); ++i) {
        size_t k = 0;
        while (k < n && (pat[k] == 'd' ? s[i + k] >= '0' && s[i + k] <= '9' : s[i + k] == pat[k])) ++k;
        if (k < n) continue;
        for (k = 0; k < n; ++k)
            if (pat[k] == 'd') s[i + k] = '0';
        i += n - 1;
    }
    return s;
}

// A name for a file of this test process under /tmp.
inline std::string temp_path(const std::string& name) {
    return "/tmp/qsr_selective_test_" + std::to_string(getpid()) + "_" + name;
}

} // namespace qsr_test
