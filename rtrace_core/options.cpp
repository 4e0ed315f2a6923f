// options.cpp: the rpict option parser shared by qsrpict, qsrtrace and rad2pov: option tables
// (args.h) that parse rpict's spelling and print its -defaults.
#include "rtrace_core/options.h"

#include "rtrace_core/error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace rt {
namespace {

void read_name_file(std::vector<std::string>& out, const std::string& path) {
    std::ifstream f(path);
    if (!f) throw system_error("cannot open modifier file \"" + path + "\"");
    for (std::string w; f >> w;)
        out.push_back(w);
}

} // namespace

std::vector<std::string> expand_option_args(int argc, char** argv) {
    std::vector<std::string> out;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto split_into = [&](const std::string& text) {
            std::istringstream in(text);
            for (std::string w; in >> w;) out.push_back(w);
        };
        if (a.size() > 1 && a[0] == '@') {
            std::ifstream f(a.substr(1));
            if (!f) throw system_error("cannot open option file \"" + a.substr(1) + "\"");
            std::stringstream ss;
            ss << f.rdbuf();
            split_into(ss.str());
        } else if (a.size() > 1 && a[0] == '$') {
            const char* v = std::getenv(a.c_str() + 1);
            if (!v) throw user_error("undefined environment variable \"" + a.substr(1) + "\"");
            split_into(v);
        } else {
            out.push_back(a);
        }
    }
    return out;
}

namespace {

// rpict's rendering options in -defaults order (the modifier lists and -af are parsed apart).
OptionTable render_table(RenderOptions& o) {
    return {
    {"-i", &o.irradiance, "-i%c\t\t\t\t# irradiance calculation %s\n", "on", "off"},
    {"-u", &o.uncorrelated, "-u%c\t\t\t\t# %s\n", "uncorrelated Monte Carlo sampling",
     "correlated quasi-Monte Carlo sampling"},
    {"-bv", &o.backvis, "-bv%c\t\t\t\t# back face visibility %s\n", "on", "off"},
    {"-dt", &o.dt, "-dt %f\t\t\t# direct threshold\n"},
    {"-dc", &o.dc, "-dc %f\t\t\t# direct certainty\n"},
    {"-dj", &o.dj, "-dj %f\t\t\t# direct jitter\n"},
    {"-ds", &o.ds, "-ds %f\t\t\t# direct sampling\n"},
    {"-dr", &o.dr, "-dr %-9d\t\t\t# direct relays\n"},
    {"-dp", &o.dp, "-dp %-9d\t\t\t# direct pretest density\n"},
    {"-dv", &o.dv, "-dv%c\t\t\t\t# direct visibility %s\n", "on", "off"},
    {"-ss", &o.ss, "-ss %f\t\t\t# specular sampling\n"},
    {"-st", &o.st, "-st %f\t\t\t# specular threshold\n"},
    {"-av", &o.av, "-av %f %f %f\t# ambient value\n"},
    {"-aw", &o.aw, "-aw %-9d\t\t\t# ambient value weight\n"},
    {"-ab", &o.ab, "-ab %-9d\t\t\t# ambient bounces\n"},
    {"-aa", &o.aa, "-aa %f\t\t\t# ambient accuracy\n"},
    {"-ar", &o.ar, "-ar %-9d\t\t\t# ambient resolution\n"},
    {"-ad", &o.ad, "-ad %-9d\t\t\t# ambient divisions\n"},
    {"-as", &o.as, "-as %-9d\t\t\t# ambient super-samples\n"},
    {"-aH", &o.ah, "-aH%c\t\t\t\t# %s ambient radii\n", "Hessian (anisotropic)", "split-sphere"},
    {"-me", &o.me, "-me %.2e %.2e %.2e\t# mist extinction coefficient\n", "", "",
     "participating media"},
    {"-ma", &o.ma, "-ma %f %f %f\t# mist scattering albedo\n", "", "",
     "participating media"},
    {"-mg", &o.mg, "-mg %f\t\t\t# mist scattering eccentricity\n", "", "",
     "participating media"},
    {"-ms", &o.ms, "-ms %f\t\t\t# mist sampling distance\n", "", "",
     "participating media"},
    {"-lr", &o.lr, "-lr %-9d\t\t\t# limit reflection\n"},
    {"-lw", &o.lw, "-lw %.2e\t\t\t# limit weight\n"},
    };
}

// rpict's picture size and pixel options in -defaults order (-pRGB goes between the two).
OptionTable size_table(PictureOptions& o) {
    return {
    {"-x", &o.xres, "-x  %-9d\t\t\t# x resolution\n"},
    {"-y", &o.yres, "-y  %-9d\t\t\t# y resolution\n"},
    };
}
OptionTable pixel_table(PictureOptions& o) {
    return {
    {"-pa", &o.pa, "-pa %f\t\t\t# pixel aspect ratio\n"},
    {"-pj", &o.pj, "-pj %f\t\t\t# pixel jitter\n"},
    {"-pm", &o.pm, "-pm %f\t\t\t# pixel motion\n", "", "", "motion blur"},
    {"-pd", &o.pd, "-pd %f\t\t\t# pixel depth-of-field\n", "", "", "depth of field"},
    {"-ps", &o.ps, "-ps %-9d\t\t\t# pixel sample\n"},
    {"-pt", &o.pt, "-pt %f\t\t\t# pixel threshold\n"},
    };
}

} // namespace

int parse_render_option(RenderOptions& o, const std::vector<std::string>& args, size_t i) {
    int n = parse_table_option(render_table(o), args, i);
    if (n >= 0) return n;
    const std::string& a = args[i];
    if (a == "-af") {
        o.af = arg_value(args, i);
        return 1;
    }
    if (a == "-ae" || a == "-ai" || a == "-aE" || a == "-aI") {
        bool include = a[2] == 'i' || a[2] == 'I';
        auto& list = include ? o.ai : o.ae;
        if (!(include ? o.ae : o.ai).empty())
            throw user_error("cannot use both -ae/-aE and -ai/-aI");
        if (a[2] == 'E' || a[2] == 'I')
            read_name_file(list, arg_value(args, i));
        else
            list.push_back(arg_value(args, i));
        return 1;
    }
    return -1;
}

int parse_picture_option(PictureOptions& o, const std::vector<std::string>& args, size_t i) {
    int n = parse_view_option(o.view, args, i, "");
    if (n < 0) n = parse_table_option(size_table(o), args, i);
    if (n < 0) n = parse_table_option(pixel_table(o), args, i);
    const std::string& a = args[i];
    if (n >= 0) {
        if (a == "-x" && o.xres <= 0) throw user_error("bad x resolution");
        if (a == "-y" && o.yres <= 0) throw user_error("bad y resolution");
        if (a == "-ps" && o.ps < 1) o.ps = 1;
        return n;
    }
    if (a == "-pRGB") return 0;
    if (a == "-pXYZ" || a == "-pc")
        throw user_error("option " + a + " (output primaries) is not supported yet");
    return -1;
}

std::string view_defaults_text(const View& v) {
    std::string s;
    char b[256];
    auto line = [&](const char* fmt, auto... x) {
        std::snprintf(b, sizeof(b), fmt, x...);
        s += b;
    };
    line("-vp %f %f %f\t# view point\n", v.vp.x, v.vp.y, v.vp.z);
    line("-vd %f %f %f\t# view direction\n", v.vdir.x, v.vdir.y, v.vdir.z);
    line("-vu %f %f %f\t# view up\n", v.vup.x, v.vup.y, v.vup.z);
    line("-vh %f\t\t\t# view horizontal size\n", v.horiz);
    line("-vv %f\t\t\t# view vertical size\n", v.vert);
    line("-vo %f\t\t\t# view fore clipping plane\n", v.vfore);
    line("-va %f\t\t\t# view aft clipping plane\n", v.vaft);
    line("-vs %f\t\t\t# view shift\n", v.hoff);
    line("-vl %f\t\t\t# view lift\n", v.voff);
    return s;
}

std::string defaults_text(const RenderOptions& render, const PictureOptions& pic) {
    RenderOptions o = render; // the tables bind variables
    PictureOptions p = pic;
    const View& v = p.view;
    char b[128];
    std::snprintf(b, sizeof(b), "-vt%c\t\t\t\t# view type %s\n", v.type,
                  v.type == 'v'   ? "perspective"
                  : v.type == 'l' ? "parallel"
                  : v.type == 'c' ? "cylindrical panorama"
                  : v.type == 'h' ? "hemispherical fisheye"
                  : v.type == 'a' ? "angular fisheye"
                                  : "planisphere (stereographic) fisheye");
    return b + view_defaults_text(v) + table_defaults(size_table(p)) +
           "-pRGB\t\t\t\t# standard RGB color output\n" + table_defaults(pixel_table(p)) +
           "-t  0        \t\t\t# time between reports\n" + "-w+\t\t\t\t# warning messages on\n" +
           table_defaults(render_table(o));
}

} // namespace rt
