// imgcmp.cpp: compares test pictures with a reference and prints RMSE, relative RMSE, PSNR, SSIM,
// FLIP (LDR or HDR) and Yee's perceptual test as one table or as JSON.
#include "recon/image_io.h"
#include "recon/metrics.h"
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/tool_main.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

const char* kTool = "imgcmp";

struct Options {
    rt::recon::MetricOptions m;
    bool json = false;
    std::string map; // per-pixel FLIP error image
    bool overwrite = false;
    bool ignore_nonfinite = false; // -if: NaN and infinite values read as 0
    std::string reference;
    std::vector<std::string> tests;
};

// The numeric options: one table parses them and makes their part of the usage text.
rt::OptionTable number_table(rt::recon::MetricOptions& m) {
    return {
        {"-ppd", &m.ppd, "", "", "", nullptr, 1e-9, HUGE_VAL, nullptr, "n"},
        {"-ft", &m.flip_threshold, "", "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "t"},
        {"-e", &m.exposure, "", "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "stops"},
        {"-yl", &m.yee_luminance, "", "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "cd/m2"},
        {"-yf", &m.yee_fov, "", "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "deg"},
        {"-n", &m.threads, "", "", "", nullptr, 0, 4096, nullptr, "threads"},
    };
}

[[noreturn]] void usage_error(const std::string& what) {
    rt::recon::MetricOptions m;
    throw rt::user_error(what + " (usage: imgcmp [-j]" + rt::table_usage(number_table(m)) +
                         "[-nf][-ny][-if][-E map.ext [-ow]] reference test [test ...]; - is"
                         " standard input)");
}

Options parse(const std::vector<std::string>& a) {
    Options o;
    std::vector<std::string> files;
    const rt::OptionTable table = number_table(o.m);
    for (size_t i = 1; i < a.size(); ++i) {
        const std::string& s = a[i];
        const int used = rt::parse_table_option(table, a, i);
        if (used >= 0)
            i += static_cast<size_t>(used);
        else if (s == "-j")
            o.json = true;
        else if (s == "-ow")
            o.overwrite = true;
        else if (s == "-nf")
            o.m.flip = false;
        else if (s == "-ny")
            o.m.yee = false;
        else if (s == "-if")
            o.ignore_nonfinite = true;
        else if (s == "-E")
            o.map = rt::arg_value(a, i++);
        else if (s.size() > 1 && s[0] == '-')
            usage_error("unknown option \"" + s + "\"");
        else
            files.push_back(s);
    }
    if (files.size() < 2) usage_error("need a reference and at least one test picture");
    if (std::count(files.begin(), files.end(), "-") > 1) usage_error("standard input (-) can be read once only");
    o.reference = files[0];
    o.tests.assign(files.begin() + 1, files.end());
    if (!o.map.empty() && o.tests.size() != 1) usage_error("-E needs exactly one test picture");
    if (!o.map.empty() && !o.m.flip) usage_error("-E writes the FLIP map: it cannot go with -nf");
    if (!o.map.empty() && !o.overwrite && rt::file_exists(o.map))
        throw rt::user_error(o.map + ": output exists (use -ow to replace it)");
    return o;
}

std::string json_string(const std::string& s) {
    std::string r = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') r += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            r += buf;
            continue;
        }
        r += c;
    }
    return r + "\"";
}

std::string json_number(double v) {
    if (!std::isfinite(v)) return "null"; // PSNR of identical pictures
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

// NaN and infinite values: every metric would be NaN. Counted and warned of; a failure of the
// picture unless -if reads them as 0.
bool finite_or_ignored(const Options& o, const std::string& name, rt::recon::Image& img) {
    const size_t n = rt::recon::count_nonfinite(img);
    if (n == 0) return true;
    size_t pixels = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3)
        pixels += !(std::isfinite(img.rgb[i]) && std::isfinite(img.rgb[i + 1]) && std::isfinite(img.rgb[i + 2]));
    const std::string what = name + ": " + std::to_string(pixels) + " non-finite pixel" + (pixels == 1 ? "" : "s") +
                             " (NaN or infinite values)";
    if (!o.ignore_nonfinite) {
        std::fprintf(stderr, "%s: warning - %s: no metrics (-if reads them as 0)\n", kTool, rt::printable(what).c_str());
        return false;
    }
    std::fprintf(stderr, "%s: warning - %s read as 0\n", kTool, rt::printable(what).c_str());
    rt::recon::zero_nonfinite(img);
    return true;
}

int run(const std::vector<std::string>& args) {
    Options o = parse(args);
    rt::recon::Image ref = rt::recon::read_image(o.reference);
    if (!finite_or_ignored(o, o.reference, ref)) return 1;
    struct Row {
        std::string name;
        rt::recon::Metrics m;
    };
    std::vector<Row> rows;
    int failures = 0;
    for (const auto& t : o.tests) {
        try {
            rt::recon::Image img = rt::recon::read_image(t);
            if (!finite_or_ignored(o, t, img)) {
                ++failures;
                continue;
            }
            std::vector<float> map;
            rt::recon::Metrics m;
            try {
                m = rt::recon::compare_images(img, ref, o.m, o.map.empty() ? nullptr : &map);
            } catch (const rt::Error& e) {
                throw rt::Error(e.kind(), t + ": " + e.what());
            }
            rows.push_back({t, m});
            if (!o.map.empty())
                rt::write_image_file(o.map, ref.width, ref.height, 1, map, kTool,
                                     rt::recon::write_options(
                                         o.map, 1, false, "FLIP error of " + t + " against " + o.reference));
        } catch (const rt::Error& e) {
            // Batch habit: report the file, go on, exit non-zero at the end.
            std::fprintf(stderr, "%s: %s\n", kTool, e.what());
            ++failures;
        }
    }
    const char* tone = ref.hdr ? "sRGB of clamp(radiance * 2^e)" : "stored display values";
    if (o.json) {
        std::printf(
            "{\n  \"reference\": %s,\n  \"hdr\": %s,\n  \"ppd\": %s,\n  \"flip_threshold\": %s,\n"
            "  \"exposure\": %s,\n  \"tone_mapping\": %s,\n  \"yee_luminance\": %s,\n"
            "  \"yee_fov\": %s,\n  \"results\": [",
            json_string(o.reference).c_str(), ref.hdr ? "true" : "false",
            json_number(o.m.ppd).c_str(), json_number(o.m.flip_threshold).c_str(),
            json_number(o.m.exposure).c_str(), json_string(tone).c_str(),
            json_number(o.m.yee_luminance).c_str(), json_number(o.m.yee_fov).c_str());
        for (size_t i = 0; i < rows.size(); ++i) {
            const auto& m = rows[i].m;
            std::printf("%s\n    {\"test\": %s, \"rmse\": %s, \"rel_rmse\": %s, \"psnr\": %s, "
                        "\"ssim\": %s, \"flip_mean\": %s, \"flip_share_above\": %s, "
                        "\"yee_failed_pixels\": %s, \"yee_failed_share\": %s",
                        i ? "," : "", json_string(rows[i].name).c_str(),
                        json_number(m.rmse).c_str(), json_number(m.rel_rmse).c_str(),
                        json_number(m.psnr).c_str(), json_number(m.ssim).c_str(),
                        json_number(m.flip_mean).c_str(), json_number(m.flip_share).c_str(),
                        m.yee_failures < 0 ? "null" : std::to_string(m.yee_failures).c_str(),
                        json_number(m.yee_share).c_str());
            if (m.hdr && o.m.flip)
                std::printf(", \"flip_start_exposure\": %s, \"flip_stop_exposure\": %s, "
                            "\"flip_exposures\": %d",
                            json_number(m.flip_hdr.start_exposure).c_str(),
                            json_number(m.flip_hdr.stop_exposure).c_str(), m.flip_hdr.exposures);
            std::printf("}");
        }
        std::printf("\n  ]\n}\n");
    } else {
        std::printf(
            "# reference %s (%s); PSNR and SSIM on %s (e = %g); %s at %.2f pixels per "
            "degree, share above %g;\n# Yee: OIIO compare_Yee at %g cd/m2, %g degrees. "
            "Paper's Table 2: mean perceptual error = FLIP mean, %% error pixels = Yee%%.\n",
            o.reference.c_str(), ref.hdr ? "HDR" : "LDR", tone, o.m.exposure,
            ref.hdr ? "HDR-FLIP" : "LDR-FLIP", o.m.ppd, o.m.flip_threshold, o.m.yee_luminance,
            o.m.yee_fov);
        std::printf("%-28s %11s %9s %8s %7s %9s %8s %8s %8s\n", "test", "RMSE", "relRMSE", "PSNR",
                    "SSIM", "FLIP", "FLIP>t", "Yee", "Yee%");
        for (const auto& r : rows) {
            const auto& m = r.m;
            char psnr[16];
            if (std::isfinite(m.psnr))
                std::snprintf(psnr, sizeof psnr, "%.2f", m.psnr);
            else
                std::snprintf(psnr, sizeof psnr, "inf");
            // Skipped metrics (-nf, -ny) print as "-".
            auto fmt = [](const char* f, double v, bool on) {
                char b[32];
                if (on)
                    std::snprintf(b, sizeof b, f, v);
                else
                    std::snprintf(b, sizeof b, "-");
                return std::string(b);
            };
            std::printf("%-28s %11.5g %9.5f %8s %7.4f %9s %8s %8s %8s\n", r.name.c_str(), m.rmse,
                        m.rel_rmse, psnr, m.ssim, fmt("%.6f", m.flip_mean, o.m.flip).c_str(),
                        fmt("%.3f%%", 100 * m.flip_share, o.m.flip).c_str(),
                        fmt("%.0f", static_cast<double>(m.yee_failures), o.m.yee).c_str(),
                        fmt("%.4f%%", 100 * m.yee_share, o.m.yee).c_str());
        }
    }
    return failures ? 1 : 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
