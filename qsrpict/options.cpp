// options.cpp: qsrpict's command line: rpict's options, the selective stage's -E* options, and
// -defaults, -version and -features.
#include "qsrpict/options.h"

#include <cmath>
#include <cstdio>

namespace qsrpict {
namespace {

const char* const kFeatures =
    "VirtualSources SecondarySources SourceSubsampling SourceVisibility AdaptiveShadowTesting\n"
    "SpecularSampling BackFaceVisibility Aliases IrradianceCalc ViewTypes=v,l,a,h,s,c\n"
    "PixelJitter PixelSampling ProgressReporting Recovery RussianRoulette Outputs=v OutputCS=RGB\n"
    "AmbientModifierSelection AmbientAveraging AmbientValueSharing\n"
    "Multithreaded ReadsRadFiles\n";

void print_version() { std::printf("%s %s (qsr selective renderer; RADIANCE 6.1 compatible)\n", kTool, QSR_VERSION); }

// The selective options with numbers, in -defaults' layout (they follow rpict's own, after -Em).
rt::OptionTable selective_table(qsr::SelectiveOptions& s) {
    return {
    {"-Et", &s.qt.threshold, "-Et %-22g# guide threshold: a guide value above it is an edge\n"},
    {"-En", &s.qt.min_leaf, "-En %-22d# smallest quadtree leaf (pixels, a power of two)\n", "", "",
     nullptr, 1, 4096, "leaf size"},
    {"-Ex", &s.qt.max_leaf, "-Ex %-22d# largest quadtree leaf (pixels, a power of two)\n", "", "",
     nullptr, 1, 4096, "leaf size"},
    {"-Ea", &s.anchors,
     "-Ea %-22d# ambient anchors this many pixels apart for sparse samples (0 = none)\n", "", "",
     nullptr, 0, 4096, "anchor spacing"},
    {"-Eg", &s.trace_step,
     "-Eg %-22d# trace the guide in the scene every this many pixels, instead of -E file (0 = off)\n", "",
     "", nullptr, 1, 1024, "guide step"},
    {"-Ed", &s.refine,
     "-Ed %-22g# split leaves whose samples differ by this, as rpict's -pt does (0 = off)\n", "", "",
     nullptr, 0, HUGE_VAL, "contrast"},
    {"-Eb", &s.predict,
     "-Eb %-22g# -ps plan: interpolate a split cell whose new samples its corners predict within this (0 = off)\n",
     "", "", nullptr, 0, HUGE_VAL, "threshold"},
    };
}

std::string selective_defaults(qsr::SelectiveOptions s) {
    char b[128];
    std::snprintf(b, sizeof b,
                  "-Em %-22s# selective mode with a guide (-E file or -Eg): quadtree, corners, adaptive or full\n",
                  qsr::mode_name(s.mode));
    return b + rt::table_defaults(selective_table(s));
}

} // namespace

Options parse(const std::vector<std::string>& args, bool& done) {
    Options o;
    done = false;
    o.command_line = kTool;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a.empty() || a[0] != '-' || a == "-") {
            o.scenes.push_back(a);
            continue;
        }
        size_t first = i;
        int n = rt::parse_picture_option(o.pic, args, i);
        if (n < 0) n = rt::parse_render_option(o.render, args, i);
        // -Eb tests rpict's own -ps plan too: it needs no guide.
        if (n < 0 && (n = rt::parse_table_option(selective_table(o.sel), args, i)) >= 0 && a != "-Eb")
            o.sel.any_given = true;
        if (n < 0) {
            auto need = [&](int k) -> const std::string& { return rt::arg_value(args, i, k); };
            if (a == "-defaults" || a == "-help") {
                std::fputs(rt::defaults_text(o.render, o.pic).c_str(), stdout);
                std::fputs(selective_defaults(o.sel).c_str(), stdout);
                done = true;
                return o;
            } else if (a == "-version") {
                print_version();
                done = true;
                return o;
            } else if (a == "-features") {
                std::fputs(kFeatures, stdout);
                done = true;
                return o;
            } else if (a == "-t") {
                o.report_interval = rt::real_arg(args, i);
                n = 1;
            } else if (rt::parse_bool_option(a, "-w", o.warnings)) {
                n = 0;
            } else if (a == "-e") {
                const std::string& v = need(1);
                if (v.find('=') != std::string::npos || v.find(':') != std::string::npos)
                    usage_error("option -e with an expression (function files) is not supported yet");
                o.error_file = v;
                n = 1;
            } else if (a == "-o") {
                o.output = need(1);
                n = 1;
            } else if (a == "-r" || a == "-ro") {
                o.recover = need(1);
                o.recover_in_place = a == "-ro";
                n = 1;
            } else if (a == "-pr") {
                o.tile = rt::TileRect{rt::int_arg(args, i, 1, 0, 1 << 20), rt::int_arg(args, i, 2, 0, 1 << 20),
                                      rt::int_arg(args, i, 3, 0, 1 << 20), rt::int_arg(args, i, 4, 0, 1 << 20)};
                if (o.tile.empty())
                    usage_error("option -pr needs x0 y0 x1 y1 with x0 < x1 and y0 < y1 (columns x0..x1-1, rows "
                                "y0..y1-1 from the top)");
                n = 4;
            } else if (a == "-pT") {
                o.grid_cols = rt::int_arg(args, i, 1, 1, 4096);
                o.grid_rows = rt::int_arg(args, i, 2, 1, 4096);
                o.grid_index = rt::int_arg(args, i, 3, 0, 4096 * 4096 - 1);
                if (o.grid_index >= o.grid_cols * o.grid_rows)
                    usage_error("option -pT " + args[i + 1] + " " + args[i + 2] + ": tile " + args[i + 3] +
                                " of " + std::to_string(o.grid_cols * o.grid_rows) + " (tiles count from 0)");
                n = 3;
            } else if (a == "-n") {
                auto v = rt::parse_int(need(1), 1, 1024);
                if (!v) usage_error("bad thread count \"" + need(1) + "\"");
                o.threads = static_cast<int>(*v);
                n = 1;
            } else if (a == "-E" || a == "-Eq" || a == "-Ep" || a == "-Eo") {
                (a == "-E"    ? o.sel.guide
                 : a == "-Eq" ? o.sel.quadtree_image
                 : a == "-Ep" ? o.sel.samples_image
                              : o.sel.guide_image) = need(1);
                o.sel.any_given |= a != "-E";
                n = 1;
            } else if (a == "-Er" || a == "-Ec") {
                (a == "-Er" ? o.rays_out : o.colours_in) = need(1);
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-Em") {
                const std::string& v = need(1);
                if (v == "quadtree" || v == "q") o.sel.mode = qsr::Mode::Quadtree;
                else if (v == "adaptive" || v == "a" || v == "srpict") o.sel.mode = qsr::Mode::Adaptive;
                else if (v == "corners" || v == "c") o.sel.mode = qsr::Mode::Corners;
                else if (v == "full" || v == "f") o.sel.mode = qsr::Mode::Full;
                else usage_error("bad mode \"" + v +
                                 "\" for option -Em (quadtree, corners, adaptive or full)");
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-S" || a == "-z" || a == "-P" || a == "-PP" || a == "-f") {
                usage_error("option " + a + " is not supported yet");
            } else if (a == "-ap" || a == "-am" || a == "-ac" || a == "-aC") {
                usage_error("option " + a + " (photon mapping) is not supported yet");
            } else if (a == "-cs" || a == "-cw") {
                usage_error("option " + a + " (spectral rendering) is not supported yet");
            } else {
                usage_error("command line error at '" + a + "'");
            }
        }
        for (size_t k = first; k <= first + n; ++k) o.command_line += " " + args[k];
        i += n;
    }
    return o;
}

} // namespace qsrpict
