// view.cpp: the view model after Radiance's image.c (setview, viewray, normaspect, viewfile).
#include "rtrace_core/view.h"

#include "rtrace_core/error.h"
#include "rtrace_core/text_lines.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

namespace rt {

std::string View::setup() {
    if (std::string("vlchas").find(type) == std::string::npos)
        return std::string("illegal view type -vt") + type;
    dir_unit = vdir;
    if (normalize(dir_unit) == 0) return "zero view direction";
    hvec = cross(dir_unit, vup);
    if (normalize(hvec) < 1e-6) return "view up parallel to view direction";
    vvec = normalized(cross(hvec, dir_unit));
    if (horiz <= kFtiny) return "illegal horizontal view size";
    if (vert <= kFtiny) return "illegal vertical view size";
    if (vaft < -kFtiny || (vaft > kFtiny && vaft <= vfore))
        return "illegal fore/aft clipping plane";
    const double d2r = kPi / 180.0;
    switch (type) {
    case 'v':
        if (horiz >= 180 - kFtiny || vert >= 180 - kFtiny) return "illegal perspective view size";
        hn = 2 * std::tan(horiz * d2r / 2);
        vn = 2 * std::tan(vert * d2r / 2);
        break;
    case 'l':
        hn = horiz;
        vn = vert;
        break;
    case 'c':
        if (horiz > 360 + kFtiny || vert >= 180 - kFtiny) return "illegal cylindrical view size";
        hn = horiz * d2r;
        vn = 2 * std::tan(vert * d2r / 2);
        break;
    case 'a':
        if (horiz > 360 + kFtiny || vert > 360 + kFtiny) return "illegal angular fisheye view size";
        hn = horiz * d2r;
        vn = vert * d2r;
        break;
    case 'h':
        if (horiz > 180 + kFtiny || vert > 180 + kFtiny) return "illegal hemispherical view size";
        hn = 2 * std::sin(horiz * d2r / 2);
        vn = 2 * std::sin(vert * d2r / 2);
        break;
    case 's':
        if (horiz >= 360 - kFtiny || vert >= 360 - kFtiny) return "illegal planisphere view size";
        hn = 2 * std::sin(horiz * d2r / 2) / (1 + std::cos(horiz * d2r / 2));
        vn = 2 * std::sin(vert * d2r / 2) / (1 + std::cos(vert * d2r / 2));
        break;
    }
    return "";
}

double View::ray(double x, double y, Vec3& org, Vec3& dir) const {
    x += hoff - 0.5;
    y += voff - 0.5;
    org = vp;
    double d;
    switch (type) {
    case 'l':
        dir = dir_unit;
        org = vp + hvec * (x * hn) + vvec * (y * vn) + dir_unit * vfore;
        return vaft > kFtiny ? vaft - vfore : 0.0;
    case 'v':
        dir = dir_unit + hvec * (x * hn) + vvec * (y * vn);
        d = normalize(dir);
        org = vp + dir * (vfore * d);
        return vaft > kFtiny ? (vaft - vfore) * d : 0.0;
    case 'h': {
        double z = 1.0 - x * x * hn * hn - y * y * vn * vn;
        if (z < 0) return -1.0;
        z = std::sqrt(z);
        dir = dir_unit * z + hvec * (x * hn) + vvec * (y * vn);
        break;
    }
    case 'c': {
        double a = x * horiz * (kPi / 180.0);
        dir = dir_unit * std::cos(a) + hvec * std::sin(a) + vvec * (y * vn);
        d = normalize(dir);
        org = vp + dir * (vfore * d);
        return vaft > kFtiny ? (vaft - vfore) * d : 0.0;
    }
    case 'a': {
        x *= horiz / 180.0;
        y *= vert / 180.0;
        d = x * x + y * y;
        if (d > 1.0) return -1.0;
        d = std::sqrt(d);
        double z = std::cos(kPi * d);
        d = d <= kFtiny ? kPi : std::sqrt(1.0 - z * z) / d;
        dir = dir_unit * z + hvec * (x * d) + vvec * (y * d);
        break;
    }
    case 's': {
        x *= hn;
        y *= vn;
        d = x * x + y * y;
        double z = (1.0 - d) / (1.0 + d);
        dir = dir_unit * z + hvec * (x * (1 + z)) + vvec * (y * (1 + z));
        break;
    }
    }
    normalize(dir);
    org = vp + dir * vfore;
    return vaft > kFtiny ? vaft - vfore : 0.0;
}

bool View::project(const Vec3& p, double& x, double& y, double& depth) const {
    Vec3 d = p - vp;
    double z = dot(d, dir_unit);
    switch (type) {
    case 'l':
        x = dot(d, hvec) / hn;
        y = dot(d, vvec) / vn;
        depth = z;
        break;
    case 'v':
        if (z <= kFtiny) return false;
        x = dot(d, hvec) / (z * hn);
        y = dot(d, vvec) / (z * vn);
        depth = length(d);
        break;
    default: {
        // Fisheyes and panoramas: invert the mapping of ray() numerically per type.
        depth = normalize(d);
        double dx = dot(d, hvec), dy = dot(d, vvec), dz = dot(d, dir_unit);
        if (type == 'h') {
            if (dz < 0) return false;
            x = dx / hn;
            y = dy / vn;
        } else if (type == 'c') {
            double a = std::atan2(dx, dz);
            x = a / (horiz * kPi / 180.0);
            double r = std::sqrt(dx * dx + dz * dz);
            y = dy / (r * vn);
        } else if (type == 'a') {
            double ang = std::acos(std::max(-1.0, std::min(1.0, dz))) / kPi;
            double s = std::sqrt(dx * dx + dy * dy);
            double f = s > kFtiny ? ang / s : 0.0;
            x = dx * f * 180.0 / horiz;
            y = dy * f * 180.0 / vert;
        } else { // 's'
            if (dz <= -1 + kFtiny) return false;
            x = dx / (1 + dz) / hn;
            y = dy / (1 + dz) / vn;
        }
    }
    }
    x += 0.5 - hoff;
    y += 0.5 - voff;
    return true;
}

std::string View::str() const {
    char buf[512];
    std::snprintf(
        buf, sizeof(buf),
        " -vt%c -vp %.7g %.7g %.7g -vd %.7g %.7g %.7g -vu %.7g %.7g %.7g -vh %.5g -vv %.5g "
        "-vo %.5g -va %.5g -vs %.5g -vl %.5g",
        type, vp.x, vp.y, vp.z, vdir.x, vdir.y, vdir.z, vup.x, vup.y, vup.z, horiz, vert, vfore,
        vaft, hoff, voff);
    return buf;
}

namespace {

// "where: " in front of a message, or nothing when the caller has no place to name.
std::string at(const std::string& where) {
    return where.empty() ? where : where + ": ";
}

double number(const std::vector<std::string>& args, size_t i, const std::string& tool) {
    if (i >= args.size())
        throw user_error(at(tool) + "missing value for option " + args[i - 1]);
    char* end = nullptr;
    double v = std::strtod(args[i].c_str(), &end);
    if (end == args[i].c_str() || *end != '\0' || !std::isfinite(v))
        throw user_error(at(tool) + "bad number \"" + args[i] + "\"");
    return v;
}

} // namespace

int parse_view_option(View& v, const std::vector<std::string>& args, size_t i,
                      const std::string& tool) {
    const std::string& a = args[i];
    if (a.size() < 3 || a[0] != '-' || a[1] != 'v') return -1;
    auto need = [&](size_t n) {
        if (i + n >= args.size()) throw user_error(at(tool) + "missing value for option " + a);
    };
    if (a.size() == 4 && a[2] == 't') {
        if (std::string("vlchas").find(a[3]) == std::string::npos)
            throw user_error(at(tool) + "unknown view type \"" + a + "\"");
        v.type = a[3];
        return 0;
    }
    if (a.size() != 3) return -1;
    // The options that take a point or vector, and those that take one number.
    const std::pair<char, Vec3 View::*> vecs[] = {
        {'p', &View::vp}, {'d', &View::vdir}, {'u', &View::vup}};
    const std::pair<char, double View::*> nums[] = {{'h', &View::horiz}, {'v', &View::vert},
                                                    {'o', &View::vfore}, {'a', &View::vaft},
                                                    {'s', &View::hoff},  {'l', &View::voff}};
    for (const auto& [c, m] : vecs)
        if (a[2] == c) {
            need(3);
            v.*m = {number(args, i + 1, tool), number(args, i + 2, tool),
                    number(args, i + 3, tool)};
            return 3;
        }
    for (const auto& [c, m] : nums)
        if (a[2] == c) {
            need(1);
            v.*m = number(args, i + 1, tool);
            return 1;
        }
    if (a[2] != 'f') return -1;
    need(1);
    read_view_file(v, args[i + 1]);
    return 1;
}

void parse_view_string(View& v, const std::string& s, const std::string& where) {
    std::istringstream in(s);
    std::vector<std::string> args;
    for (std::string w; in >> w;)
        args.push_back(w);
    for (size_t i = 0; i < args.size(); ++i) {
        int n = parse_view_option(v, args, i, where);
        if (n < 0) throw user_error(where + ": bad view option \"" + args[i] + "\"");
        i += n;
    }
}

void read_view_file(View& v, const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw Error(ErrorKind::System,
                    "cannot open view file \"" + path + "\": " + std::strerror(errno));
    TextLines lines(f, "#?");
    std::string line;
    bool found = false;
    while (lines.next(line)) {
        const bool header = lines.in_header();
        if (header && line.empty()) break; // end of a picture's header
        std::string where = path + ":" + std::to_string(lines.number());
        size_t p = line.find_first_not_of(" \t");
        if (p == std::string::npos) continue;
        std::string rest;
        if (line.compare(p, 5, "VIEW=") == 0) {
            rest = line.substr(p + 5);
        } else if (!header) {
            size_t e = line.find_first_of(" \t", p);
            std::string prog = line.substr(p, e == std::string::npos ? std::string::npos : e - p);
            auto slash = prog.rfind('/');
            if (slash != std::string::npos) prog = prog.substr(slash + 1);
            static const char* const kViewProgs[] = {"rview",   "rvu",     "rpict",   "rpiece",
                                                     "pinterp", "qsrpict", "snapshot"};
            bool ok = false;
            for (auto* n : kViewProgs)
                ok |= prog == n;
            if (!ok) continue;
            rest = e == std::string::npos ? "" : line.substr(e);
        } else {
            continue;
        }
        // Command lines carry other options too: take only the view ones.
        std::istringstream in(rest);
        std::vector<std::string> args;
        for (std::string w; in >> w;)
            args.push_back(w);
        for (size_t i = 0; i < args.size(); ++i) {
            if (args[i].rfind("-v", 0) != 0) continue;
            int n = parse_view_option(v, args, i, where);
            if (n < 0) continue;
            i += n;
            found = true;
        }
    }
    if (!found) throw user_error(path + ": no view in view file");
}

void normaspect(double va, double& ap, int& xres, int& yres) {
    if (ap <= kFtiny)
        ap = va * xres / yres;
    else if (va * xres > ap * yres)
        xres = static_cast<int>(yres / va * ap + 0.5);
    else
        yres = static_cast<int>(xres * va / ap + 0.5);
}

} // namespace rt
