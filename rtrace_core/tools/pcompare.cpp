// pcompare.cpp: prints the fair comparison of a test picture against a reference picture
// (channel means, their relative difference, rRMS at full resolution and of 4x4 block means) and,
// given limits, exits 1 when the test picture is outside them (for tests and Makefiles). Both are
// compared in radiance (each divided by its header's EXPOSURE); -s shrinks the test picture by
// box averaging first (a render at N times the reference's resolution).
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/picture_stats.h"
#include "rtrace_core/tool_main.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

namespace {

void usage() {
    std::fprintf(stderr,
                 "usage: pcompare [-m maxmeandiff] [-f maxrrms] [-r maxrrms4] "
                 "[-c maxrrms4clamped] [-s n] reference.hdr test.hdr\n"
                 "  -m f  largest allowed relative difference of a channel mean (0.02 = 2%%)\n"
                 "  -r f  largest allowed rRMS of 4x4 block means\n"
                 "  -c f  largest allowed rRMS of 4x4 block means after clamping at 4x the "
                 "reference mean\n"
                 "  -f f  largest allowed rRMS at the reference's resolution\n"
                 "  -s n  average the test picture over n x n blocks first\n");
}

// The picture in radiance: its values divided by its exposure (EXPOSURE lines then removed).
void to_radiance(rt::Picture& p) {
    const double e = p.header.exposure();
    if (e == 1 || !(e > 0)) return;
    for (float& v : p.rgb)
        v = static_cast<float>(v / e);
}

// Box averaging over n x n blocks (a partial block at an edge is dropped).
rt::Picture shrink(const rt::Picture& p, int n) {
    rt::Picture s;
    s.width = p.width / n, s.height = p.height / n;
    s.rgb.assign(3 * static_cast<std::size_t>(s.width) * s.height, 0.0f);
    for (int y = 0; y < s.height * n; ++y)
        for (int x = 0; x < s.width * n; ++x)
            for (int c = 0; c < 3; ++c)
                s.px(x / n, y / n)[c] += p.px(x, y)[c] / static_cast<float>(n * n);
    return s;
}

int run(int argc, char** argv) {
    double max_mean = -1, max_r4 = -1, max_r4c = -1, max_rrms = -1;
    int shrink_by = 1;
    int i = 1;
    for (; i < argc && argv[i][0] == '-' && argv[i][1]; ++i) {
        if (i + 1 >= argc) {
            usage();
            return 1;
        }
        const std::optional<double> value = rt::parse_real(argv[i + 1]);
        if (!value) throw rt::user_error("bad number \"" + std::string(argv[i + 1]) + "\"");
        const double v = *value;
        if (!std::strcmp(argv[i], "-m"))
            max_mean = v;
        else if (!std::strcmp(argv[i], "-r"))
            max_r4 = v;
        else if (!std::strcmp(argv[i], "-c"))
            max_r4c = v;
        else if (!std::strcmp(argv[i], "-f"))
            max_rrms = v;
        else if (!std::strcmp(argv[i], "-s") && v >= 1 && v <= 64 && v == std::floor(v))
            shrink_by = static_cast<int>(v);
        else {
            usage();
            return 1;
        }
        ++i;
    }
    if (argc - i != 2) {
        usage();
        return 1;
    }
    rt::Picture a = rt::read_picture_file(argv[i]);
    rt::Picture b = rt::read_picture_file(argv[i + 1]);
    to_radiance(a);
    to_radiance(b);
    if (shrink_by > 1) b = shrink(b, shrink_by);
    rt::RefComparison c = rt::compare_to_reference(a, b);
    std::printf("ref mean   %.4g %.4g %.4g\n", c.ref_mean[0], c.ref_mean[1], c.ref_mean[2]);
    std::printf("test mean  %.4g %.4g %.4g\n", c.test_mean[0], c.test_mean[1], c.test_mean[2]);
    std::printf("mean diff  %+.2f%% %+.2f%% %+.2f%%\n", 100 * c.mean_rel_diff[0],
                100 * c.mean_rel_diff[1], 100 * c.mean_rel_diff[2]);
    std::printf("rrms %.4f  rrms4 %.4f  rrms4_clamped %.4f%s\n", c.rrms, c.rrms4,
                c.rrms4_clamped, c.has_nan ? "  (NaN/Inf/negative values!)" : "");
    bool fail = c.has_nan;
    std::string why = c.has_nan ? "NaN, Inf or negative values" : "";
    for (int k = 0; k < 3; ++k)
        if (max_mean >= 0 && std::fabs(c.mean_rel_diff[k]) > max_mean) {
            fail = true;
            why = "channel mean differs by more than the limit";
        }
    for (int k = 0; k < 3; ++k)
        if (max_mean >= 0 && c.ref_mean[k] == 0 && c.test_mean[k] > 1e-9) {
            fail = true;
            why = "reference is black, test is not";
        }
    if (max_rrms >= 0 && c.rrms > max_rrms) {
        fail = true;
        why = "rrms above the limit";
    }
    if (max_r4 >= 0 && c.rrms4 > max_r4) {
        fail = true;
        why = "rrms4 above the limit";
    }
    if (max_r4c >= 0 && c.rrms4_clamped > max_r4c) {
        fail = true;
        why = "rrms4_clamped above the limit";
    }
    if (fail) {
        std::printf("FAIL: %s\n", why.c_str());
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("pcompare", run, argc, argv); }
