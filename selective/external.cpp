// external.cpp: the plan's rays for another renderer (-Er) and its colours back into the
// selective picture (-Ec); the format is rtrace's ASCII ray input and -fa -ov value output.
#include "selective/external.h"

#include "rtrace_core/error.h"
#include "rtrace_core/text_lines.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>

namespace qsr {

void write_plan_rays(std::ostream& out, const Plan& plan, const rt::View& view) {
    char b[256];
    for (const auto& unit : plan.unit_samples)
        for (const rt::Sample& s : unit) {
            rt::Vec3 org, dir;
            const double tmax = view.ray(s.px / plan.width, s.py / plan.height, org, dir);
            if (tmax < -rt::kFtiny) {
                org = dir = rt::Vec3{0, 0, 0};
            } else if (tmax > rt::kFtiny) {
                dir *= tmax;
            }
            std::snprintf(b, sizeof b, "%.17g %.17g %.17g %.17g %.17g %.17g\n", org.x, org.y, org.z,
                          dir.x, dir.y, dir.z);
            out << b;
        }
}

namespace {

// Splits a line into white-space separated words.
std::vector<std::string> words(const std::string& line) {
    std::vector<std::string> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
            ++i;
        size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
            ++j;
        if (j > i) w.push_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

} // namespace

std::vector<float> read_plan_colours(std::istream& in, const std::string& name, uint64_t samples) {
    std::vector<float> rgb;
    rgb.reserve(3 * samples);
    auto fail = [&](long line, const std::string& what) {
        throw rt::user_error(name, static_cast<int>(line), what);
    };
    std::string line;
    uint64_t got = 0;
    // rtrace without -h: its header, up to the empty line, says what follows.
    rt::TextLines lines(in, "#?RADIANCE");
    while (lines.next(line)) {
        const long n = lines.number();
        if (lines.in_header()) {
            if (line.rfind("FORMAT=", 0) == 0) {
                std::string f = line.substr(7);
                f.erase(0, f.find_first_not_of(" \t"));
                if (f != "ascii")
                    fail(n, "the colours are FORMAT=" + f +
                                "; -Ec reads ASCII (rtrace -fa -ov, or -faa)");
            }
            continue;
        }
        const std::vector<std::string> w = words(line);
        if (w.empty()) continue;
        if (w.size() != 3)
            fail(n, std::to_string(w.size()) +
                        " values where a colour \"r g b\" was expected (rtrace -ov gives 3)");
        if (got == samples)
            fail(n, "more colours than the plan's " + std::to_string(samples) + " rays");
        for (const std::string& s : w) {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || *end || !std::isfinite(v))
                fail(n, "bad colour value \"" + s + "\" (want r g b, as rtrace -fa -ov writes)");
            // As qsrpict's own rays: never a negative in a picture.
            rgb.push_back(v > 0 ? static_cast<float>(v) : 0.0f);
        }
        ++got;
    }
    if (in.bad()) throw rt::system_error("cannot read colours from \"" + name + "\"");
    if (got < samples)
        fail(lines.number() + 1, "the colours end after " + std::to_string(got) + " of the plan's " +
                        std::to_string(samples) + " rays (one \"r g b\" line per -Er ray)");
    return rgb;
}

void emit_plan_colours(const Plan& plan, const std::vector<float>& colours, int first_row,
                       const std::function<void(int, const float*, const uint8_t*)>& emit) {
    const int W = plan.width, H = plan.height;
    std::vector<float> rgb(static_cast<size_t>(3) * W * H, 0.0f);
    size_t k = 0;
    for (const auto& unit : plan.unit_samples)
        for (const rt::Sample& s : unit) {
            float* px = &rgb[3 * (static_cast<size_t>(s.row) * W + s.x)];
            for (int i = 0; i < 3; ++i)
                px[i] = colours[3 * k + i];
            ++k;
        }
    // The interpolated modes' blocks, as render_plan fills them.
    const auto& ap = plan.adaptive;
    for (int r = first_row; r < H; ++r) {
        float* row = &rgb[3 * static_cast<size_t>(r) * W];
        if (plan.interpolated()) ap.fill_row(r, rgb.data(), row);
        emit(r, row, plan.sparse() ? &plan.sampled[static_cast<size_t>(r) * W] : nullptr);
    }
}

} // namespace qsr
