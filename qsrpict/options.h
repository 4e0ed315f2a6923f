// options.h: qsrpict's options: rpict's, qsrpict's own (-n, -o, -ro, the tiles -pr and -pT) and the selective stage's
// (-E and -E*), and their parser.
#pragma once
#include "rtrace_core/error.h"
#include "rtrace_core/options.h"
#include "rtrace_core/tile.h"
#include "selective/plan.h"

#include <string>
#include <vector>

namespace qsrpict {

inline constexpr const char* kTool = "qsrpict";

struct Options {
    rt::RenderOptions render;
    rt::PictureOptions pic;
    double report_interval = 0; // -t
    bool warnings = true;       // -w
    std::string error_file;     // -e file
    std::string output;         // -o
    std::string recover;        // -r / -ro
    bool recover_in_place = false;
    int threads = 0;            // -n, 0 = all cores
    qsr::SelectiveOptions sel; // -E and the -E* options
    std::string rays_out;      // -Er: the plan's rays for another renderer, instead of tracing
    std::string colours_in;    // -Ec: that renderer's colours, one per ray, into the picture
    rt::TileRect tile;         // -pr x0 y0 x1 y1: a tile of the picture (empty: all of it)
    int grid_cols = 0, grid_rows = 0, grid_index = -1; // -pT cols rows index: a tile of a grid
    std::vector<std::string> scenes;
    std::string command_line;

    bool selective() const { return sel.selective(); }
    // With -Er and -Ec another renderer traces the plan.
    bool external() const { return !rays_out.empty() || !colours_in.empty(); }
    bool tiled() const { return !tile.empty() || grid_index >= 0; }
};

[[noreturn]] inline void usage_error(const std::string& what) { throw rt::user_error(what); }

// Parses the command line (expanded by rt::expand_option_args). With -defaults, -help, -version
// or -features it prints the answer to stdout and sets done.
Options parse(const std::vector<std::string>& args, bool& done);

} // namespace qsrpict
