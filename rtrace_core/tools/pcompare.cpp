// pcompare.cpp: prints the fair comparison of a test picture against a reference picture
// (channel means, their relative difference, rRMS at full resolution and of 4x4 block means) and,
// given limits, exits 1 when the test picture is outside them (for tests and Makefiles).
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
                 "usage: pcompare [-m maxmeandiff] [-f maxrrms] [-r maxrrms4] [-c maxrrms4clamped] "
                 "[-a | -g r] [-u] reference.hdr test.hdr\n"
                 "  -m f  largest allowed relative difference of a channel mean (0.02 = 2%%)\n"
                 "  -r f  largest allowed rRMS of 4x4 block means\n"
                 "  -c f  largest allowed rRMS of 4x4 block means after clamping at 4x the "
                 "reference mean\n"
                 "  -f f  largest allowed rRMS at the reference's resolution\n"
                 "  -a    average the test picture down to the reference's size (a whole factor)\n"
                 "  -g r  the same with pfilt's Gaussian of radius r (reference pixels), as -r r\n"
                 "  -u    compare radiances: each picture's values over its header's EXPOSURE\n");
}

// The test picture reduced by a whole factor to the reference's size (Radiance's suite renders
// large and filters down; a smaller render filtered alike compares with it): a box, or with
// radius r > 0 pfilt's Gaussian (weights exp(-(d/r)^2), d in output pixels, cut at 1.5 r as
// its CHECKRAD).
rt::Picture average_down(const rt::Picture& p, int w, int h, double r) {
    if (w <= 0 || h <= 0 || p.width % w || p.height % h || p.width / w != p.height / h)
        throw rt::user_error("-a: the test picture (" + std::to_string(p.width) + "x" +
                             std::to_string(p.height) + ") is not a whole multiple of the reference (" +
                             std::to_string(w) + "x" + std::to_string(h) + ")");
    const int f = p.width / w;
    rt::Picture out;
    out.width = w;
    out.height = h;
    out.header = p.header;
    out.rows_read = h;
    out.rgb.assign(3 * static_cast<size_t>(w) * h, 0.f);
    const int reach = r > 0 ? static_cast<int>(std::ceil(1.5 * r * f)) : 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double sum[3] = {0, 0, 0}, wsum = 0;
            for (int j = y * f - reach; j < (y + 1) * f + reach; ++j)
                for (int i = x * f - reach; i < (x + 1) * f + reach; ++i) {
                    if (i < 0 || j < 0 || i >= p.width || j >= p.height) continue;
                    double wt = 1;
                    if (r > 0) {
                        double dx = ((i + .5) / f - (x + .5)) / r, dy = ((j + .5) / f - (y + .5)) / r;
                        if (dx * dx + dy * dy > 2.25) continue;
                        wt = std::exp(-(dx * dx + dy * dy));
                    }
                    for (int c = 0; c < 3; ++c)
                        sum[c] += wt * p.px(i, j)[c];
                    wsum += wt;
                }
            for (int c = 0; c < 3; ++c)
                out.px(x, y)[c] = static_cast<float>(sum[c] / wsum);
        }
    return out;
}

void to_radiance(rt::Picture& p) {
    const double e = p.header.exposure();
    if (e > 0 && e != 1)
        for (float& v : p.rgb)
            v = static_cast<float>(v / e);
}

int run(int argc, char** argv) {
    double max_mean = -1, max_r4 = -1, max_r4c = -1, max_rrms = -1;
    bool average = false, radiance = false;
    double radius = 0;
    int i = 1;
    for (; i < argc && argv[i][0] == '-' && argv[i][1]; ++i) {
        if (!std::strcmp(argv[i], "-a") || !std::strcmp(argv[i], "-u")) {
            (argv[i][1] == 'a' ? average : radiance) = true;
            continue;
        }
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
        else if (!std::strcmp(argv[i], "-g") && v > 0)
            average = true, radius = v;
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
    if (average && (b.width != a.width || b.height != a.height)) b = average_down(b, a.width, a.height, radius);
    if (radiance) {
        to_radiance(a);
        to_radiance(b);
    }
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
