// options.cpp: qsrpict's command line: rpict's options, the selective stage's -E* options, and
// -defaults, -version and -features.
#include "qsrpict/options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace qsrpict {
namespace {

const char* const kFeatures =
    "VirtualSources SecondarySources SourceSubsampling SourceVisibility AdaptiveShadowTesting\n"
    "SpecularSampling BackFaceVisibility Aliases IrradianceCalc ViewTypes=v,l,a,h,s,c\n"
    "PixelJitter PixelSampling ProgressReporting Recovery RussianRoulette Outputs=v OutputCS=RGB\n"
    "AmbientModifierSelection AmbientAveraging AmbientValueSharing\n"
    "Multithreaded ReadsRadFiles\n";

void print_version() { std::printf("%s %s (qsr selective renderer; RADIANCE 6.1 compatible)\n", kTool, QSR_VERSION); }

// The selective options, in -defaults' layout (they follow rpict's own).
std::string selective_defaults(const qsr::SelectiveOptions& s) {
    char b[1024];
    std::snprintf(b, sizeof b,
                  "-Em %-22s# selective mode with a guide (-E file): quadtree, corners, adaptive or full\n"
                  "-Et %-22g# guide threshold: a guide value above it is an edge\n"
                  "-En %-22d# smallest quadtree leaf (pixels, a power of two)\n"
                  "-Ex %-22d# largest quadtree leaf (pixels, a power of two)\n"
                  "-Ea %-22d# ambient anchors this many pixels apart for sparse samples (0 = none)\n"
                  "-Ed %-22g# split leaves whose samples differ by this, as rpict's -pt does (0 = off)\n",
                  qsr::mode_name(s.mode), s.qt.threshold, s.qt.min_leaf, s.qt.max_leaf, s.anchors, s.refine);
    return b;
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
        int n = rt::parse_picture_option(o.pic, args, i, kTool);
        if (n < 0) n = rt::parse_render_option(o.render, args, i, kTool);
        if (n < 0) {
            auto need = [&](int k) -> const std::string& {
                if (i + k >= args.size()) usage_error(std::string(kTool) + ": missing value for option " + a);
                return args[i + k];
            };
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
                char* end;
                o.report_interval = std::strtod(need(1).c_str(), &end);
                if (*end) usage_error(std::string(kTool) + ": bad number \"" + need(1) + "\" for option -t");
                n = 1;
            } else if (rt::parse_bool_option(a, "-w", o.warnings)) {
                n = 0;
            } else if (a == "-e") {
                const std::string& v = need(1);
                if (v.find('=') != std::string::npos || v.find(':') != std::string::npos)
                    usage_error(std::string(kTool) + ": option -e with an expression (function files) is not supported yet");
                o.error_file = v;
                n = 1;
            } else if (a == "-o") {
                o.output = need(1);
                n = 1;
            } else if (a == "-r" || a == "-ro") {
                o.recover = need(1);
                o.recover_in_place = a == "-ro";
                n = 1;
            } else if (a == "-n") {
                char* end;
                long v = std::strtol(need(1).c_str(), &end, 10);
                if (*end || v < 1 || v > 1024) usage_error(std::string(kTool) + ": bad thread count \"" + need(1) + "\"");
                o.threads = static_cast<int>(v);
                n = 1;
            } else if (a == "-E" || a == "-Eq" || a == "-Ep") {
                (a == "-E" ? o.sel.guide : a == "-Eq" ? o.sel.quadtree_image : o.sel.samples_image) = need(1);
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
                else usage_error(std::string(kTool) + ": bad mode \"" + v +
                                 "\" for option -Em (quadtree, corners, adaptive or full)");
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-Et") {
                char* end;
                o.sel.qt.threshold = std::strtod(need(1).c_str(), &end);
                if (*end || need(1).empty() || !std::isfinite(o.sel.qt.threshold))
                    usage_error(std::string(kTool) + ": bad number \"" + need(1) + "\" for option -Et");
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-Ed") {
                char* end;
                o.sel.refine = std::strtod(need(1).c_str(), &end);
                if (*end || need(1).empty() || !std::isfinite(o.sel.refine) || o.sel.refine < 0)
                    usage_error(std::string(kTool) + ": bad contrast \"" + need(1) + "\" for option -Ed");
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-Ea") {
                char* end;
                long v = std::strtol(need(1).c_str(), &end, 10);
                if (*end || need(1).empty() || v < 0 || v > 4096)
                    usage_error(std::string(kTool) + ": bad anchor spacing \"" + need(1) + "\" for option -Ea");
                o.sel.anchors = static_cast<int>(v);
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-En" || a == "-Ex") {
                char* end;
                long v = std::strtol(need(1).c_str(), &end, 10);
                if (*end || need(1).empty() || v < 1 || v > 4096)
                    usage_error(std::string(kTool) + ": bad leaf size \"" + need(1) + "\" for option " + a);
                (a == "-En" ? o.sel.qt.min_leaf : o.sel.qt.max_leaf) = static_cast<int>(v);
                o.sel.any_given = true;
                n = 1;
            } else if (a == "-S" || a == "-z" || a == "-P" || a == "-PP" || a == "-f") {
                usage_error(std::string(kTool) + ": option " + a + " is not supported yet");
            } else if (a == "-ap" || a == "-am" || a == "-ac" || a == "-aC") {
                usage_error(std::string(kTool) + ": option " + a + " (photon mapping) is not supported yet");
            } else if (a == "-cs" || a == "-cw") {
                usage_error(std::string(kTool) + ": option " + a + " (spectral rendering) is not supported yet");
            } else {
                usage_error(std::string(kTool) + ": command line error at '" + a + "'");
            }
        }
        for (size_t k = first; k <= first + n; ++k) o.command_line += " " + args[k];
        i += n;
    }
    return o;
}

} // namespace qsrpict
