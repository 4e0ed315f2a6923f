// snapshot.h: the snapshot tool as a library: options (qsrpict's scene and view input plus the
// output options), the whole run (read, context, shadows, draw, edges, write) and its timings.
#pragma once
#include "rtrace_core/view.h"
#include "snapshot/edges.h"
#include "snapshot/raster.h"

#include <future>
#include <string>
#include <vector>

namespace rt {
namespace snap {

struct SnapshotOptions {
    std::vector<std::string> scenes; // scene files in order, "-" = standard input
    View view;
    int xres = 512, yres = 512;       // -x -y, fitted to the view as rpict does
    double pixel_aspect = 1;          // -pa
    RasterOptions render;             // -av -M -dv -Rf -T
    EdgeOptions edges;                // -Et -Es
    int edge_bits = 0;                // -Eb 8|32 (0: by format)
    std::string preview;              // -o (standard output when no output is named)
    std::string edge_map;             // -E
    std::string gbuffer;              // -G
    bool gbuffer_zip = false;         // -Gz: ZIP-compress the G-buffer
    int report = 0;                   // -t N: timings and what was engaged, on stderr
    bool warnings = true;             // -w
    bool print_defaults = false;      // -defaults
    bool print_version = false;       // -version
    std::string command;              // for headers
    std::vector<std::string> ignored; // rpict options accepted for compatibility, unused here
};

// Parses argv (args[0] is the program). Throws rt::Error (user) naming the bad option. Checks the
// options against each other (outputs must not exist yet, the view must be valid) before any work.
SnapshotOptions parse_options(const std::vector<std::string>& args);
// Every effective option with a comment, as rpict -defaults prints them.
std::string defaults_text(const SnapshotOptions& opt);

struct Timings {
    double read = 0, context = 0, setup = 0, shadows = 0, env = 0, draw = 0, edges = 0, write = 0,
           total = 0;
};

struct SnapshotResult {
    Frame frame;
    std::vector<float> edges; // empty unless an edge map was asked for (or always_edges)
    Timings times;
    RasterStats stats;
    std::string renderer; // GL_RENDERER
    std::vector<std::string> warnings;
    std::vector<std::string> notes; // for -t reports
    int xres = 0, yres = 0;
    // With background_teardown: the renderer's and GL context's teardown (~5 ms), which the
    // result's destruction waits for.
    std::future<void> teardown;
};

// Reads the scene, renders the view and computes the edge map (when asked or always_edges),
// without writing anything. Throws rt::Error. With background_teardown the GL context is
// destroyed on a thread of its own (result.teardown), overlapping the edge map and the writing:
// for a tool that makes one context; others should not have two contexts alive at once.
SnapshotResult render_snapshot(const SnapshotOptions& opt, bool always_edges = false,
                               bool background_teardown = false);
// Writes the outputs that opt names (the preview on stdout when none is named).
void write_outputs(const SnapshotOptions& opt, SnapshotResult& r);

} // namespace snap
} // namespace rt
