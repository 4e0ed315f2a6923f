// main.cpp: qsrpict, a drop-in replacement for Radiance's rpict: same options, same defaults, same
// picture on stdout (or -o), with threads (-n) and recovery (-r, -ro); with a guide (-E) it is the
// paper's selective renderer and writes a sparse sample picture (selective/stage.h).
#include "qsrpict/checks.h"
#include "qsrpict/header.h"
#include "qsrpict/options.h"
#include "qsrpict/output.h"
#include "qsrpict/report.h"
#include "qsrpict/stats_line.h"
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/image_file.h"
#include "rtrace_core/mat_func.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/tool_main.h"
#include "selective/external.h"
#include "selective/sparse_ambient.h"
#include "selective/stage.h"
#include "selective/trace_guide.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <memory>
#include <thread>
#include <unistd.h>

namespace qsrpict {
namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// SIGINT, SIGTERM and SIGHUP end the render between units, leaving a picture to recover.
void catch_signals() {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_signal);
}

// -e file: messages appended to it instead of standard error.
void open_error_file(const Options& o) {
    if (!o.error_file.empty() && !std::freopen(o.error_file.c_str(), "a", stderr))
        throw rt::system_error("cannot open error file \"" + o.error_file + "\"");
}

void warn(const Options& o, const std::vector<std::string>& warnings) {
    if (o.warnings)
        for (auto& w : warnings) std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
}

// The scene; none where another renderer traces (-Er, -Ec), whose ambient file (-af) it is too.
rt::Scene read_scenes(Options& o) {
    if (o.external()) {
        o.render.af.clear();
        return rt::Scene();
    }
    rt::SceneReadOptions so;
    so.tools_dir = rt::executable_dir();
    rt::Scene scene = rt::read_scene(o.scenes, so);
    warn(o, scene.warnings);
    return scene;
}

// rpict's -ps plan for the picture (the selective stage may guide it: Stage::configure).
rt::FrameOptions frame_options(const Options& o, int xres, int yres) {
    rt::FrameOptions fo;
    fo.xres = xres;
    fo.yres = yres;
    fo.pj = o.pic.pj;
    fo.ps = o.pic.ps;
    fo.pt = o.pic.pt;
    fo.predict = o.sel.predict;
    fo.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    fo.seed = o.render.uncorrelated ? static_cast<uint64_t>(std::time(nullptr)) ^ (static_cast<uint64_t>(getpid()) << 32) : 0;
    return fo;
}

// What the render itself found: patterns' domain errors, a picture that saw no scene, and
// non-finite pixels (a defect to hear of, so said also with -w-).
void warn_after_render(const Options& o, const rt::Scene& scene, const rt::Renderer& ren,
                       uint64_t written_nonfinite) {
    if (std::string w = rt::pattern_warning(scene); !w.empty()) warn(o, {w});
    if (std::string w = rt::function_material_warning(scene); !w.empty()) warn(o, {w});
    if (!g_stop.load()) warn(o, ren.render_warnings());
    if (const uint64_t bad = ren.stats().nonfinite.load() + written_nonfinite)
        std::fprintf(stderr, "%s: warning - %s\n", kTool, rt::nonfinite_warning(bad).c_str());
}

std::string guide_nonfinite_warning(const Options& o, const qsr::Stage& stage) {
    return o.sel.guide + ": " + std::to_string(stage.guide_nonfinite()) +
           " non-finite guide pixels (NaN or infinite) read as 0, no edge there";
}

// -Eg: the guide traced in the scene (selective/trace_guide.h), its rays and time kept for the
// report; -Eo writes it as the plan reads it.
std::unique_ptr<qsr::Stage> traced_stage(const Options& o, rt::Renderer& ren, const rt::FrameOptions& fo,
                                         Times& times) {
    const Stopwatch sw;
    qsr::TraceGuideOptions to;
    to.step = o.sel.trace_step;
    to.threads = fo.threads;
    to.seed = fo.seed;
    qsr::TracedGuide g = qsr::trace_guide_rows(ren, o.pic.view, fo.xres, fo.yres, to);
    times.guide_s = sw.seconds();
    times.guide_cpu = sw.cpu();
    times.guide_rays = g.rays;
    times.guide_primary = g.primary;
    if (!o.sel.guide_image.empty()) rt::write_image_rows(o.sel.guide_image, *g.rows, o.command_line);
    return std::make_unique<qsr::Stage>(o.sel, std::make_unique<rt::GuideRows>(std::move(g.rows)), fo.xres,
                                        fo.yres, o.external());
}

// An interrupted render: the rows written stay, to be recovered (a whole picture's, with -r/-ro).
int interrupted(PictureOutput& out, int rows_written, int rows, bool whole) {
    std::fprintf(stderr, "%s: interrupted after %d of %d scanlines%s\n", kTool, rows_written, rows,
                 whole ? "; recover with -ro or -r" : "");
    out.abandon();
    return 3;
}

int run(int argc, char** argv) {
    Times times;
    bool done = false;
    Options o = parse(rt::expand_option_args(argc, argv), done);
    if (done) return 0;
    open_error_file(o);
    Recovery recovery; // -r, -ro: the picture's view and size are the render's (as rpict)
    recovery.open(o);
    check_options(o); // the options against each other, the scene files and the outputs
    const PictureSize size = picture_size(o);
    const int xres = size.xres, yres = size.yres;
    const rt::TileRect tile = tile_rect(o, size); // -pr, -pT: the picture written is this tile
    const bool external = o.external(); // another renderer traces (-Er, -Ec): no scene is read
    std::unique_ptr<qsr::Stage> stage;  // the selective stage: reads the guide
    if (o.selective() && o.sel.trace_step == 0) stage = std::make_unique<qsr::Stage>(o.sel, xres, yres);

    const rt::Scene scene = read_scenes(o);
    rt::Renderer ren(scene, o.render);
    if (!external) warn(o, ren.warnings());
    warn(o, ren.ambient().warnings());

    rt::FrameOptions fo = frame_options(o, xres, yres);
    fo.region = tile;
    if (o.sel.trace_step > 0) stage = traced_stage(o, ren, fo, times);
    if (stage) stage->configure(fo);
    rt::FrameRenderer frame(ren, o.pic.view, fo);
    const Stopwatch plan_time;
    if (stage) stage->make_plan(frame, o.pic.pj, fo.seed, o.command_line); // reads the whole guide
    if (stage && o.sel.trace_step == 0 && stage->guide_nonfinite()) warn(o, {guide_nonfinite_warning(o, *stage)});
    qsr::Plan* const plan = stage ? &stage->plan() : nullptr;
    const bool corners = stage && stage->corners();
    const bool anchored = stage && stage->anchored(o.render, !external);
    const qsr::AmbientChain amb =
        qsr::install_ambient(ren, anchored ? plan : nullptr, o.sel.anchors, o.report_interval > 0);
    if (anchored) stage->share_ambient();
    times.plan_s = plan_time.seconds();
    const uint64_t planned_samples = plan ? plan->samples : 0;
    if (stage && stage->refines()) { // every sample traced now: the header holds the refined count
        const Stopwatch refine_time;
        stage->refine(frame, fo.threads, amb.hook);
        times.refine_s = refine_time.seconds();
        times.refine_cpu = refine_time.cpu();
    }
    if (!o.rays_out.empty()) { // the rays instead of a picture
        write_rays(o, stage->units());
        stage->write_pictures(o.command_line);
        return 0;
    }
    std::unique_ptr<ColoursIn> colours; // -Ec: read as the picture is written
    if (!o.colours_in.empty()) colours = std::make_unique<ColoursIn>(o, plan->samples);

    rt::PictureHeader header = picture_header(o, recovery.head(), size.pa, plan, anchored);
    if (!tile.empty()) header.lines.push_back(rt::tile_header_line(tile, xres, yres));
    StatsLine stats; // a fresh selective picture gets its rays and time in the header when done
    if (stage && o.recover.empty()) stats.reserve(o, header);
    PictureOutput out(o);
    std::ios::sync_with_stdio(false);
    const int out_rows = tile.empty() ? yres : tile.height(); // what this run writes
    rt::PictureWriter writer(out.stream(), header, tile.empty() ? xres : tile.width(), out_rows);
    const int first_row = recovery.copy_rows(writer); // the rows done, as they were
    out.stream().flush();
    if (plan && !corners) stage->write_pictures(o.command_line);

    catch_signals();
    times.render_begun();
    if (o.report_interval > 0) report_start(o, ren, fo, plan, corners, planned_samples, times);
    Reporter reporter(o.report_interval, [&] {
        const double rows = stage ? stage->rows_done(frame) : frame.progress() * out_rows;
        progress_line(ren, 100.0 * (first_row + rows) / out_rows, times.render.seconds());
    });
    auto emit = [&](int, const float* rgb, const uint8_t* sampled) {
        writer.write_row(rgb, sampled);
        out.stream().flush();
    };
    if (colours)
        colours->emit(stage->units(), first_row, emit);
    else if (stage)
        stage->render(frame, fo.threads, first_row, emit, &g_stop, amb.hook);
    else
        frame.render(first_row, [&](int r, const float* rgb) { emit(r, rgb, nullptr); }, &g_stop);
    reporter.stop();
    ren.ambient().finish(); // -af: the last records, also when interrupted
    warn_after_render(o, scene, ren, writer.nonfinite());
    out.stream().flush();
    if (!out.stream()) throw rt::system_error(std::string(kTool) + ": write error");
    if (g_stop.load()) return interrupted(out, writer.rows_written(), out_rows, tile.empty());
    out.commit();
    if (corners) { // what was traced is known now
        stage->finish(frame);
        stage->write_pictures(o.command_line);
    }
    times.render_ended();
    const std::string text = plan ? render_stats(o, ren, *plan, times.wall, times.guide_primary) : "";
    if (stats.reserved()) {
        out.close_file();
        stats.fill(o, header, text);
    }
    if (o.report_interval > 0) {
        progress_line(ren, 100.0, times.render.seconds());
        report_end(o, ren, frame, fo, plan, text, amb.timer, times);
    }
    return 0;
}

} // namespace
} // namespace qsrpict

int main(int argc, char** argv) { return rt::tool_main(qsrpict::kTool, qsrpict::run, argc, argv); }
