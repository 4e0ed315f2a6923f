// snapshot.cpp: option parsing and the run: read the scene, make the context, shadow maps,
// environment maps, draw, edge map, write, each step timed for -t.
#include "snapshot/snapshot.h"

#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/options.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/scene_lexer.h"
#include "snapshot/gl_context.h"
#include "snapshot/lights.h"
#include "snapshot/placed.h"
#include "snapshot/outputs.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <future>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace rt {
namespace snap {
namespace {

// Curved surfaces and mirrors that instances and meshes may add to the preview, moved into the
// world once per placement (each a few hundred bytes of GPU data); their flat surfaces are drawn
// instanced, one copy per file, and need no limit.
constexpr size_t kMaxPlacedSurfaces = 4000000;

double now() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// snapshot's own options, in -defaults order (-Es, a word, goes between the two tables).
OptionTable head_table(SnapshotOptions& o) {
    return {
        {"-x", &o.xres, "-x  %-8d\t\t# x resolution\n"},
        {"-y", &o.yres, "-y  %-8d\t\t# y resolution\n"},
        {"-pa", &o.pixel_aspect, "-pa %f\t\t\t# pixel aspect ratio\n"},
        {"-av", &o.render.ambient, "-av %f %f %f\t# ambient value\n"},
        {"-dv", &o.render.shadows, "-dv%c\t\t\t\t# direct visibility (shadow maps)\n"},
        {"-Rf", &o.render.reflections,
         "-Rf%c\t\t\t\t# reflections (planar mirrors, environment maps)\n"},
        {"-M", &o.render.shadow_res, "-M  %-8d\t\t# shadow map resolution\n"},
        {"-T", &o.render.tolerance_px, "-T  %f\t\t# tessellation tolerance (pixels)\n"},
        {"-Et", &o.edges.threshold,
         "-Et %f\t\t# edge threshold (ln luminance step; 0 = magnitude)\n"},
    };
}

OptionTable tail_table(SnapshotOptions& o) {
    return {
        {"-Eb", &o.edge_bits, "-Eb %d\t\t\t\t# edge map bits (8, 32; 0 = by format)\n"},
        {"-Gz", &o.gbuffer_zip, "-Gz%c\t\t\t\t# ZIP-compress the G-buffer\n"},
        {"-t", &o.report, "-t  %d\t\t\t\t# report timings\n"},
        {"-w", &o.warnings, "-w%c\t\t\t\t# warning messages\n"},
    };
}

bool is_toggle(const std::string& arg, const std::string& base) {
    bool v = false;
    return parse_bool_option(arg, base, v);
}

std::string quote_args(const std::vector<std::string>& args) {
    std::string s;
    for (size_t i = 0; i < args.size(); ++i) {
        if (i) s += ' ';
        s += i == 0 ? std::string("snapshot") : quote_word(args[i]);
    }
    return s;
}

// The outputs and the words: -o -E -G -Es, -defaults, -version. Returns the words used or -1.
int parse_own_option(SnapshotOptions& o, const Args& a, size_t i) {
    const std::string& s = a[i];
    if (s == "-o" || s == "-E" || s == "-G") {
        (s == "-o" ? o.preview : s == "-E" ? o.edge_map : o.gbuffer) = arg_value(a, i);
        return 1;
    }
    if (s == "-Es") {
        const std::string& v = arg_value(a, i);
        if (v != "l" && v != "g" && v != "lg" && v != "gl")
            throw user_error("option -Es takes l (luminance), g (geometry) or lg, not \"" + v +
                             "\"");
        o.edges.luminance = v.find('l') != std::string::npos;
        o.edges.geometry = v.find('g') != std::string::npos;
        return 1;
    }
    if (s == "-Ed")
        throw user_error("option -Ed is qsrpict's refinement contrast; snapshot's edge map bits "
                         "are -Eb");
    if (s == "-defaults" || s == "-version") {
        (s == "-defaults" ? o.print_defaults : o.print_version) = true;
        return 0;
    }
    return -1;
}

// rpict's rendering options: snapshot takes them so that the same option list can be given to
// both tools, and has no use for them (a rasteriser has no ray-tracing parameters).
int parse_rpict_option(SnapshotOptions& o, const Args& a, size_t i) {
    static const char* const kOne[] = {"-ps", "-pt", "-pj", "-pm", "-pd", "-dt", "-dc", "-dj",
                                       "-ds", "-dr", "-dp", "-ss", "-st", "-aw", "-ab", "-aa",
                                       "-ar", "-ad", "-as", "-lr", "-lw", "-mg", "-ms", "-am",
                                       "-n",  "-af", "-ae", "-ai", "-aE", "-aI"};
    static const char* const kToggles[] = {"-bv", "-i", "-u", "-I"};
    static const char* const kRefused[] = {"-e", "-r", "-ro", "-z", "-S", "-P", "-PP", "-R"};
    const std::string& s = a[i];
    for (auto* k : kOne)
        if (s == k) {
            o.ignored.push_back(s + " " + arg_value(a, i));
            return 1;
        }
    if (s == "-me" || s == "-ma") {
        o.ignored.push_back(s + " " + arg_value(a, i, 1) + " " + arg_value(a, i, 2) + " " +
                            arg_value(a, i, 3));
        return 3;
    }
    for (auto* k : kToggles)
        if (is_toggle(s, k)) {
            o.ignored.push_back(s);
            return 0;
        }
    for (auto* k : kRefused)
        if (s == k) throw user_error("option " + s + " is an rpict option snapshot does not support");
    return -1;
}

} // namespace

SnapshotOptions parse_options(const std::vector<std::string>& a) {
    SnapshotOptions o;
    o.command = quote_args(a);
    const OptionTable head = head_table(o), tail = tail_table(o);
    for (size_t i = 1; i < a.size(); ++i) {
        const std::string& s = a[i];
        if (s.size() < 2 || s[0] != '-' || s == "-") {
            o.scenes.push_back(s);
            continue;
        }
        int used = parse_view_option(o.view, a, i, "");
        if (used < 0) used = parse_table_option(head, a, i);
        if (used < 0) used = parse_table_option(tail, a, i);
        if (used < 0) used = parse_own_option(o, a, i);
        if (used < 0) used = parse_rpict_option(o, a, i);
        if (used < 0) throw user_error("unknown option \"" + s + "\"");
        i += static_cast<size_t>(used);
    }
    if (o.print_defaults || o.print_version) return o;
    // Check everything against everything before any work.
    if (o.xres <= 0 || o.yres <= 0)
        throw user_error("resolution must be positive (-x " + std::to_string(o.xres) + " -y " +
                         std::to_string(o.yres) + ")");
    if (o.xres > 16384 || o.yres > 16384)
        throw user_error("resolution above 16384 is not supported");
    if (o.pixel_aspect < 0) throw user_error("negative pixel aspect ratio (-pa)");
    if (o.render.shadow_res < 16 || o.render.shadow_res > 8192)
        throw user_error("option -M takes 16 to 8192");
    if (!(o.render.tolerance_px > 0)) throw user_error("option -T needs a positive tolerance");
    if (o.edges.threshold < 0) throw user_error("option -Et needs a threshold of 0 or more");
    if (o.edge_bits != 0 && o.edge_bits != 8 && o.edge_bits != 32)
        throw user_error("option -Eb takes 8 or 32");
    if (o.scenes.empty()) throw user_error("no scene files given");
    std::string err = o.view.setup();
    if (!err.empty()) throw user_error("bad view: " + err);
    normaspect(o.view.aspect(), o.pixel_aspect, o.xres, o.yres);
    if (o.xres <= 0 || o.yres <= 0) throw user_error("resolution fitted to the view is empty");
    std::vector<std::string> outs;
    for (auto* p : {&o.preview, &o.edge_map, &o.gbuffer})
        if (!p->empty()) {
            if (file_exists(*p))
                throw user_error("output \"" + *p + "\" exists; snapshot never writes over a file");
            for (auto& q : outs)
                if (q == *p) throw user_error("\"" + *p + "\" named for two outputs");
            outs.push_back(*p);
        }
    if (!o.gbuffer.empty() && o.gbuffer.size() >= 4 &&
        o.gbuffer.compare(o.gbuffer.size() - 4, 4, ".exr") != 0)
        throw user_error("G-buffer \"" + o.gbuffer + "\" must be an OpenEXR file (.exr)");
    return o;
}

std::string defaults_text(const SnapshotOptions& opt) {
    SnapshotOptions o = opt; // the tables bind variables
    std::string s = std::string("-vt") + o.view.type + "\t\t\t\t# view type\n" +
                    view_defaults_text(o.view) + table_defaults(head_table(o));
    s += std::string("-Es ") + (o.edges.luminance ? "l" : "") + (o.edges.geometry ? "g" : "") +
         "\t\t\t\t# edge sources (l: luminance, g: geometry)\n";
    return s + table_defaults(tail_table(o));
}

SnapshotResult render_snapshot(const SnapshotOptions& opt, bool always_edges,
                               bool background_teardown) {
    SnapshotResult r;
    double t0 = now();
    SceneReadOptions so;
    so.tools_dir = executable_dir();
    Scene scene = read_scene(opt.scenes, so);
    r.warnings = scene.warnings;
    for (const auto& m : scene.materials)
        if (m->type == MatType::Antimatter)
            throw user_error(m->loc.file, m->loc.line,
                             "antimatter \"" + m->name + "\" is not drawn yet");
    // Instances and meshes: each file's flat surfaces drawn instanced, once per placement; their
    // curved surfaces and mirrors placed in the world, drawn as the scene's own.
    std::string placed_warning;
    auto placed = std::make_shared<Placements>(
        place_instances(scene, opt.render.reflections, kMaxPlacedSurfaces, &placed_warning));
    if (!placed_warning.empty()) r.warnings.push_back(placed_warning);
    size_t drawable = placed->instanced_surfaces();
    for (auto& s : scene.surfaces)
        drawable += s.type != SurfType::Source;
    if (scene.surfaces.empty() && placed->list.empty()) {
        std::string names;
        for (auto& f : opt.scenes)
            names += (names.empty() ? "" : " ") + (f == "-" ? std::string("(standard input)") : f);
        throw user_error("empty scene: no surfaces in " + names);
    }
    double t1 = now();
    r.times.read = t1 - t0;

    auto gl = std::make_unique<GlContext>();
    r.renderer = gl->renderer();
    double t2 = now();
    r.times.context = t2 - t1;

    LightOptions lopt;
    lopt.lit_surfaces = placed->own_surfaces; // sources inside instances light nothing
    LightSet lights = collect_lights(scene, lopt);
    r.notes = lights.notes;
    if (lights.lights.empty() && opt.render.ambient.is_black())
        r.warnings.push_back(
            "the scene has no light sources and -av is 0: only emitters will show in the preview");
    auto ren = std::make_unique<Rasterizer>(scene, lights, opt.view, opt.xres, opt.yres, opt.render,
                                            placed.get());
    double t3 = now();
    r.times.setup = t3 - t2;
    ren->render_shadow_maps();
    double t4 = now();
    r.times.shadows = t4 - t3;
    ren->render_environment_maps();
    double t5 = now();
    r.times.env = t5 - t4;
    r.frame = ren->render();
    r.stats = ren->stats();
    // Nothing below needs GL. The renderer goes first (its GL objects), then the context.
    if (background_teardown) {
        gl->release();
        r.teardown = std::async(std::launch::async,
                                [gl = std::move(gl), ren = std::move(ren), placed]() mutable {
                                    gl->make_current();
                                    ren.reset();
                                    gl.reset();
                                    placed.reset();
                                });
    } else {
        ren.reset();
        gl.reset();
    }
    double t6 = now();
    r.times.draw = t6 - t5;
    r.xres = opt.xres;
    r.yres = opt.yres;

    size_t hit = 0, lit = 0;
    for (size_t i = 0; i < r.frame.id.size(); ++i) {
        hit += r.frame.id[i] != 0;
        lit += r.frame.color[3 * i] > 0 || r.frame.color[3 * i + 1] > 0 ||
               r.frame.color[3 * i + 2] > 0;
    }
    if (hit == 0)
        r.warnings.push_back(
            drawable == 0
                ? "the scene has only distant sources and the view sees none of them: every pixel "
                  "is empty"
                : "the view sees no surface: every pixel is background (check -vp and -vd)");
    else if (lit == 0)
        r.warnings.push_back(
            "the preview is black everywhere: no light reaches what the view sees");
    if (!opt.edge_map.empty() || always_edges) {
        r.edges = edge_map(r.frame, opt.edges);
        size_t marked = 0;
        for (float e : r.edges)
            marked += e > 0;
        if (marked == 0) r.warnings.push_back("the edge map is empty: it would guide no samples");
    }
    r.times.edges = now() - t6;
    return r;
}

void write_outputs(const SnapshotOptions& opt, SnapshotResult& r) {
    double t0 = now();
    OutputInfo info;
    info.command = opt.command;
    info.view = opt.view.str();
    info.pixel_aspect = opt.pixel_aspect;
    bool any = !opt.preview.empty() || !opt.edge_map.empty() || !opt.gbuffer.empty();
    // The G-buffer (the largest file) is written on a second thread beside the preview and the
    // edge map: the renderer's threads are idle by now. Both finish before any error is thrown.
    std::future<void> gbuffer;
    if (!opt.gbuffer.empty())
        gbuffer = std::async(std::launch::async,
                             [&] { write_gbuffer(opt.gbuffer, r.frame, info, opt.gbuffer_zip); });
    std::exception_ptr failed;
    try {
        if (!opt.preview.empty()) write_preview(opt.preview, r.frame, info);
        if (!opt.edge_map.empty())
            write_edge_map(opt.edge_map, r.edges, r.frame.width, r.frame.height, opt.edge_bits,
                           info);
        if (!any) write_preview("-", r.frame, info);
    } catch (...) {
        failed = std::current_exception();
    }
    if (gbuffer.valid()) gbuffer.wait();
    if (failed) std::rethrow_exception(failed);
    if (gbuffer.valid()) gbuffer.get();
    r.times.write = now() - t0;
}

} // namespace snap
} // namespace rt
