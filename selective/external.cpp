// external.cpp: the plan's rays for another renderer (-Er) and its colours back into the
// selective picture (-Ec); the format is rtrace's ASCII ray input and -fa -ov value output.
#include "selective/external.h"

#include "rtrace_core/error.h"
#include "rtrace_core/text_lines.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <istream>
#include <map>
#include <ostream>

namespace qsr {

namespace {

void write_ray(std::ostream& out, const Plan& plan, const rt::View& view, const rt::Sample& s) {
    char b[256];
    rt::Vec3 org, dir;
    const double tmax = view.ray(s.px / plan.width, s.py / plan.height, org, dir);
    if (tmax < -rt::kFtiny) {
        org = dir = rt::Vec3{0, 0, 0};
    } else if (tmax > rt::kFtiny) {
        dir *= tmax;
    }
    std::snprintf(b, sizeof b, "%.17g %.17g %.17g %.17g %.17g %.17g\n", org.x, org.y, org.z, dir.x, dir.y,
                  dir.z);
    out << b;
}

} // namespace

void write_plan_rays(std::ostream& out, const Plan& plan, const rt::View& view) {
    WholeUnits units(plan);
    write_plan_rays(out, units, view);
}

void write_plan_rays(std::ostream& out, UnitSource& units, const rt::View& view) {
    const Plan& plan = units.plan();
    units.begin_pass(0);
    for (size_t u = 0; u < units.units(); ++u) {
        for (const rt::Sample& s : units.unit(u).samples) write_ray(out, plan, view, s);
        units.release_below(u + 1);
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

ColourReader::ColourReader(std::istream& in, const std::string& name, uint64_t samples)
    : in_(in), name_(name), samples_(samples), lines_(in, "#?RADIANCE") {}

void ColourReader::fail(long line, const std::string& what) const {
    throw rt::user_error(name_, static_cast<int>(line), what);
}

bool ColourReader::values(std::vector<std::string>& w) {
    std::string line;
    // rtrace without -h: its header, up to the empty line, says what follows.
    while (lines_.next(line)) {
        const long n = lines_.number();
        if (lines_.in_header()) {
            if (line.rfind("FORMAT=", 0) == 0) {
                std::string f = line.substr(7);
                f.erase(0, f.find_first_not_of(" \t"));
                if (f != "ascii") fail(n, "the colours are FORMAT=" + f + "; -Ec reads ASCII (rtrace -fa -ov, or -faa)");
            }
            continue;
        }
        w = words(line);
        if (w.empty()) continue;
        if (w.size() != 3)
            fail(n, std::to_string(w.size()) + " values where a colour \"r g b\" was expected (rtrace -ov gives 3)");
        return true;
    }
    if (in_.bad()) throw rt::system_error("cannot read colours from \"" + name_ + "\"");
    return false;
}

void ColourReader::next(float* rgb) {
    std::vector<std::string> w;
    if (!values(w))
        fail(lines_.number() + 1, "the colours end after " + std::to_string(got_) + " of the plan's " +
                                      std::to_string(samples_) + " rays (one \"r g b\" line per -Er ray)");
    for (int i = 0; i < 3; ++i) {
        const std::string& s = w[static_cast<size_t>(i)];
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end || !std::isfinite(v))
            fail(lines_.number(), "bad colour value \"" + s + "\" (want r g b, as rtrace -fa -ov writes)");
        // As qsrpict's own rays: never a negative in a picture.
        rgb[i] = v > 0 ? static_cast<float>(v) : 0.0f;
    }
    ++got_;
}

void ColourReader::finish() {
    std::vector<std::string> w;
    if (values(w)) fail(lines_.number(), "more colours than the plan's " + std::to_string(samples_) + " rays");
    if (got_ < samples_)
        fail(lines_.number() + 1, "the colours end after " + std::to_string(got_) + " of the plan's " +
                                      std::to_string(samples_) + " rays (one \"r g b\" line per -Er ray)");
}

std::vector<float> read_plan_colours(std::istream& in, const std::string& name, uint64_t samples) {
    std::vector<float> rgb(3 * samples);
    ColourReader r(in, name, samples);
    for (uint64_t k = 0; k < samples; ++k) r.next(&rgb[3 * k]);
    r.finish();
    return rgb;
}

void emit_plan_colours(const Plan& plan, const std::vector<float>& colours, int first_row,
                       const std::function<void(int, const float*, const uint8_t*)>& emit) {
    WholeUnits units(plan);
    size_t k = 0;
    emit_unit_colours(units, [&](float* rgb) {
        std::copy(&colours[3 * k], &colours[3 * k + 3], rgb);
        ++k;
    }, first_row, emit);
}

void emit_unit_colours(UnitSource& units, const std::function<void(float*)>& next_colour, int first_row,
                       const std::function<void(int, const float*, const uint8_t*)>& emit) {
    const Plan& plan = units.plan();
    const int W = plan.width;
    const size_t nu = units.units();
    // The rows of the units read and not yet written (and the corner rows the next unit's blocks
    // are filled in from), as render_units keeps them.
    std::map<int, std::vector<float>> rows;
    auto row = [&](int r) -> float* {
        std::vector<float>& v = rows[r];
        if (v.empty()) v.assign(3 * static_cast<size_t>(W), 0.0f);
        return v.data();
    };
    auto row_at = [&](int r) -> const float* { return row(r); };
    auto emit_unit = [&](size_t u) {
        const PlanUnit& pu = units.unit(u);
        for (int r = pu.row0; r < pu.row1; ++r) {
            float* rgb = row(r);
            if (plan.interpolated()) fill_unit_row(pu, W, r, row_at, rgb);
            if (r >= first_row) emit(r, rgb, plan.sparse() ? &pu.sampled[static_cast<size_t>(r - pu.row0) * W] : nullptr);
        }
        int keep = pu.row1;
        if (plan.interpolated() && u + 1 < nu) {
            const PlanUnit& next = units.unit(u + 1);
            for (int32_t k : next.owner)
                if (k >= 0) keep = std::min(keep, next.cells[static_cast<size_t>(k)].ra);
        }
        rows.erase(rows.begin(), rows.lower_bound(keep));
    };
    // Every unit's colours, in plan order (those of the rows before first_row too); a unit's rows
    // go out once it is read, the interpolated modes' once the next unit is.
    units.begin_pass(0);
    for (size_t u = 0; u < nu; ++u) {
        for (const rt::Sample& s : units.unit(u).samples) next_colour(row(s.row) + 3 * static_cast<size_t>(s.x));
        if (!plan.needs_next()) {
            emit_unit(u);
            units.release_below(u + 1);
        } else if (u > 0) {
            emit_unit(u - 1);
            units.release_below(u);
        }
    }
    if (plan.needs_next() && nu > 0) emit_unit(nu - 1);
}

} // namespace qsr
