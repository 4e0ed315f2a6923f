// checks.cpp: qsrpict's options checked against each other, the scene files and the outputs
// before any work (see checks.h).
#include "qsrpict/checks.h"

#include "rtrace_core/frame.h"
#include "rtrace_core/picture.h"
#include "selective/guide.h"

#include <fstream>
#include <sys/stat.h>

namespace qsrpict {
namespace {

bool file_exists(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

} // namespace

void check_options(Options& o) {
    // With -Er and -Ec another renderer traces: the scene files may be given (the same command line
    // serves both ends of the pipe) but are not read.
    const bool external = o.external();
    if (o.scenes.empty() && !external)
        usage_error(std::string(kTool) + ": no scene file given (qsrpict reads .rad scene files, or - for stdin)");
    for (auto& f : o.scenes) {
        if (f == "-" || external || (!f.empty() && f[0] == '!')) continue; // ! = a command, as oconv
        std::ifstream in(f, std::ios::binary);
        if (!in) throw rt::system_error(std::string(kTool) + ": cannot open scene file \"" + f + "\"");
    }
    // Check the options against each other before any work.
    if (std::string err = o.pic.view.setup(); !err.empty()) usage_error(std::string(kTool) + ": " + err);
    if (!o.output.empty() && file_exists(o.output) && !(o.recover_in_place && o.recover == o.output))
        usage_error(std::string(kTool) + ": output file \"" + o.output + "\" exists (qsrpict never overwrites)");
    if (o.recover_in_place && !o.output.empty() && o.output != o.recover)
        usage_error(std::string(kTool) + ": -ro recovers into its own file; do not also give -o");
    const bool selective = o.selective();
    if (!selective && (o.sel.any_given || !o.sel.quadtree_image.empty() || !o.sel.samples_image.empty() ||
                       !o.sel.guide_image.empty()))
        usage_error(std::string(kTool) + ": the -E* options need a guide (-E file or -Eg step)");
    if (!o.sel.guide.empty() && o.sel.trace_step > 0)
        usage_error(std::string(kTool) + ": -E reads the guide and -Eg traces it: give one of them");
    if (!o.sel.guide_image.empty() && o.sel.trace_step == 0)
        usage_error(std::string(kTool) + ": -Eo writes the traced guide: it needs -Eg");
    if (external && o.sel.trace_step > 0)
        usage_error(std::string(kTool) + ": -Eg traces the guide in the scene: not with -Er or -Ec");
    if (std::string err = rt::check(o.sel.qt); selective && !err.empty())
        usage_error(std::string(kTool) + ": " + err);
    if (!o.rays_out.empty() && !o.colours_in.empty())
        usage_error(std::string(kTool) + ": -Er writes the plan's rays and -Ec reads their colours: give one of them");
    if (!o.rays_out.empty() && (!o.output.empty() || !o.recover.empty()))
        usage_error(std::string(kTool) + ": -Er writes rays, not a picture: do not also give -o, -r or -ro");
    if (!o.colours_in.empty() && !o.recover.empty())
        usage_error(std::string(kTool) + ": -Ec with -r or -ro is not supported yet");
    if (external && o.sel.mode == qsr::Mode::Corners)
        usage_error(std::string(kTool) + ": -Em corners plans as it traces: not with -Er or -Ec");
    if (external && o.sel.refine > 0)
        usage_error(std::string(kTool) + ": -Ed refines the plan by the traced values: not with -Er or -Ec");
    if (selective && o.sel.refine > 0 && o.sel.mode != qsr::Mode::Quadtree && o.sel.mode != qsr::Mode::Corners)
        usage_error(std::string(kTool) + ": -Ed refines quadtree leaves: it needs -Em quadtree or -Em corners");
    // -Eb cuts the contrast test's splits short: it needs a -ps grid and that test on its cells.
    if (o.sel.predict > 0 && selective && o.sel.mode != qsr::Mode::Corners)
        usage_error(std::string(kTool) + ": -Eb tests the -ps plan's split cells: with a guide it needs -Em corners");
    if (o.sel.predict > 0 && selective && o.sel.refine <= 0)
        usage_error(std::string(kTool) + ": -Eb with -Em corners cuts -Ed's contrast test short: it needs -Ed");
    if (o.sel.predict > 0 && !selective && o.pic.ps <= 1)
        usage_error(std::string(kTool) + ": -Eb tests the -ps plan's split cells: it needs -ps 2 or more");
    if (o.rays_out != "" && o.rays_out != "-" && file_exists(o.rays_out))
        usage_error(std::string(kTool) + ": output file \"" + o.rays_out + "\" exists (qsrpict never overwrites)");
    if (!o.tile.empty() && o.grid_index >= 0)
        usage_error(std::string(kTool) + ": -pr and -pT both give the tile: give one of them");
    if (o.tiled() && external)
        usage_error(std::string(kTool) + ": a tile (-pr, -pT) with -Er or -Ec is not supported yet");
    if (o.tiled() && selective && o.sel.mode == qsr::Mode::Quadtree && o.sel.refine > 0)
        usage_error(std::string(kTool) + ": -Ed on the quadtree traces the whole picture: not with a tile (-pr, -pT)");
    if (o.tiled() && (!o.sel.quadtree_image.empty() || !o.sel.samples_image.empty() || !o.sel.guide_image.empty()))
        usage_error(std::string(kTool) + ": -Eq, -Ep and -Eo picture the whole plan: not with a tile (-pr, -pT)");
    if (o.tiled() && !o.recover.empty())
        usage_error(std::string(kTool) + ": recovering a tile (-r, -ro with -pr or -pT) is not supported yet; "
                                         "render the tile again");
    // Each picture its own file: the plan's pictures are written as the plan is made, before the
    // picture, and none replaces another.
    const std::pair<const char*, std::string> outputs[] = {{"-o", o.output},
                                                           {"-Eq", o.sel.quadtree_image},
                                                           {"-Ep", o.sel.samples_image},
                                                           {"-Eo", o.sel.guide_image}};
    for (size_t i = 0; i < 4; ++i)
        for (size_t j = i + 1; j < 4; ++j)
            if (!outputs[i].second.empty() && outputs[i].second == outputs[j].second)
                usage_error(std::string(kTool) + ": " + outputs[i].first + " and " + outputs[j].first + " both write \"" +
                            outputs[i].second + "\": give each its own file");
    for (const std::string& f : {o.sel.quadtree_image, o.sel.samples_image, o.sel.guide_image}) {
        if (f.empty()) continue;
        if (file_exists(f))
            usage_error(std::string(kTool) + ": output file \"" + f + "\" exists (qsrpict never overwrites)");
        rt::check_image_name(f);
    }
}

PictureSize picture_size(const Options& o) {
    PictureSize s{o.pic.xres, o.pic.yres, o.pic.pa};
    rt::normaspect(o.pic.view.aspect(), s.pa, s.xres, s.yres);
    if (s.xres <= 0 || s.yres <= 0) usage_error(std::string(kTool) + ": resolution too small for this view");
    return s;
}

rt::TileRect tile_rect(const Options& o, const PictureSize& size) {
    if (!o.tiled()) return rt::TileRect();
    // The grid the tiles' edges follow: the frame's -ps (the corners mode's is -Ex), the quadtree's
    // units of rows.
    const bool sel = o.selective();
    const int ps = !sel ? o.pic.ps : o.sel.mode == qsr::Mode::Corners ? o.sel.qt.max_leaf : 1;
    if (o.grid_index >= 0 && (o.grid_cols > size.xres || o.grid_rows > size.yres))
        usage_error(std::string(kTool) + ": -pT: a " + std::to_string(o.grid_cols) + "x" + std::to_string(o.grid_rows) +
                    " grid of tiles over a " + std::to_string(size.xres) + "x" + std::to_string(size.yres) +
                    " picture (at most one tile a pixel)");
    const rt::TileRect t = o.grid_index < 0 ? o.tile
                                            : rt::grid_tile(size.xres, size.yres, o.grid_cols, o.grid_rows, o.grid_index,
                                                            rt::chunk_span(ps), rt::band_height(ps));
    if (std::string err = rt::check_tile(t, size.xres, size.yres); !err.empty())
        usage_error(std::string(kTool) + ": " + (o.grid_index < 0 ? "-pr: " : "-pT: ") + err);
    return t;
}

} // namespace qsrpict
