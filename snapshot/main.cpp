// main.cpp: snapshot, the rasterised preview, edge map and G-buffer (see docs/snapshot.md).
#include "rtrace_core/error.h"
#include "rtrace_core/tool_main.h"
#include "snapshot/snapshot.h"

#include <chrono>
#include <cstdio>
#include <unistd.h>

namespace {

using namespace rt::snap;

// -t: what was drawn, what was engaged and each step's time, on stderr.
void report(const SnapshotOptions& opt, const SnapshotResult& r, double total) {
    const Timings& t = r.times;
    const RasterStats& s = r.stats;
    std::fprintf(stderr,
                 "snapshot: %dx%d, %zu triangles, %d point + %d distant sources, %d shadow maps, "
                 "%d mirrors, %d environment maps%s (%s)\n",
                 r.xres, r.yres, s.triangles, s.point_lights, s.distant_lights, s.shadow_maps,
                 s.mirrors, s.env_maps, s.cube_faces ? ", drawn through 6 cube faces" : "",
                 r.renderer.c_str());
    if (s.placements)
        std::fprintf(stderr,
                     "snapshot: instances and meshes: %d placements of %d files, %zu triangles "
                     "drawn instanced\n",
                     s.placements, s.placed_files, s.instanced_triangles);
    for (auto& n : r.notes)
        std::fprintf(stderr, "snapshot: %s\n", n.c_str());
    if (!opt.ignored.empty()) {
        std::string ig;
        for (auto& i : opt.ignored)
            ig += " " + i;
        std::fprintf(stderr, "snapshot: rpict options without effect here:%s\n", ig.c_str());
    }
    std::fprintf(stderr,
                 "snapshot: times (s): read %.4f  context %.4f  setup %.4f  shadow maps "
                 "%.4f  env maps %.4f  "
                 "draw %.4f  edge map %.4f  write %.4f  total %.4f\n",
                 t.read, t.context, t.setup, t.shadows, t.env, t.draw, t.edges, t.write, total);
}

int run(int argc, char** argv) {
    auto start = std::chrono::steady_clock::now();
    SnapshotOptions opt = parse_options(std::vector<std::string>(argv, argv + argc));
    if (opt.print_version) {
        std::printf("snapshot (qsr %s)\n", QSR_VERSION);
        return 0;
    }
    if (opt.print_defaults) {
        std::fputs(defaults_text(opt).c_str(), stdout);
        return 0;
    }
    if (opt.preview.empty() && opt.edge_map.empty() && opt.gbuffer.empty() &&
        isatty(STDOUT_FILENO))
        throw rt::user_error("no output named (-o, -E, -G) and standard output is a terminal");
    SnapshotResult r = render_snapshot(opt, false, true);
    if (opt.warnings)
        for (auto& w : r.warnings)
            std::fprintf(stderr, "snapshot: warning - %s\n", w.c_str());
    write_outputs(opt, r);
    if (opt.report > 0)
        report(opt, r,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("snapshot", run, argc, argv); }
