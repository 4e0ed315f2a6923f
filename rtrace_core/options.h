// options.h: rpict's rendering options with rpict's defaults, and the shared parser for them.
#pragma once
#include "rtrace_core/args.h"
#include "rtrace_core/vec.h"
#include "rtrace_core/view.h"

#include <string>
#include <vector>

namespace rt {

// Every option of rpict that changes the rendering (radiance-notes section 2), with rpict's
// default.
struct RenderOptions {
    // direct
    double dj = 0, ds = 0.25, dt = 0.05, dc = 0.5;
    int dr = 1, dp = 512;
    bool dv = true;
    // specular
    double ss = 1.0, st = 0.15;
    // ambient
    Color av{0, 0, 0};
    int aw = 0, ab = 0, ar = 64, ad = 512, as = 128;
    double aa = 0.2;
    // -aH: Hessian-based anisotropic record radii, as stock 6.1 (docs/ambient.md); -aH- gives the
    // split-sphere radii.
    bool ah = true;
    std::string af;
    std::vector<std::string> ae, ai; // excluded / included modifiers (only one list may be used)
    // limits
    int lr = 7;
    double lw = 1e-4;
    // misc
    bool irradiance = false;   // -i
    bool backvis = true;       // -bv
    bool uncorrelated = false; // -u
    // medium (-m*): only the defaults are supported
    Color me{0, 0, 0}, ma{0, 0, 0};
    double mg = 0, ms = 0;
};

// Picture options of rpict.
struct PictureOptions {
    View view;
    int xres = 512, yres = 512;
    double pa = 1.0, pj = 0.67, pt = 0.05, pm = 0, pd = 0;
    int ps = 4;
};

// Parses one rendering option (-d* -s* -a* -l* -i -bv -u -m*) at args[i]; returns the number of
// extra arguments consumed or -1 if args[i] is not one of them. Throws rt::Error for bad values.
int parse_render_option(RenderOptions& o, const std::vector<std::string>& args, size_t i);
// Parses -x -y -pa -pj -ps -pt -pm -pd and every -v* option.
int parse_picture_option(PictureOptions& o, const std::vector<std::string>& args, size_t i);
// The command line after Radiance's expansions: @file (options read from a file) and $EVAR
// (options from an environment variable), split at blanks. argv[0] is left out.
std::vector<std::string> expand_option_args(int argc, char** argv);
// rpict -defaults output for these options.
std::string defaults_text(const RenderOptions& o, const PictureOptions& p);
// The -defaults lines of the view's -vp -vd -vu -vh -vv -vo -va -vs -vl (without -vt).
std::string view_defaults_text(const View& v);

} // namespace rt
