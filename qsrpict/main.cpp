// main.cpp: qsrpict, a drop-in replacement for Radiance's rpict: same options, same defaults, same
// picture on stdout (or -o), with threads (-n) and recovery (-r, -ro); with a guide (-E) it is the
// paper's selective renderer and writes a sparse sample picture (selective.h).
#include "qsrpict/external.h"
#include "qsrpict/selective.h"
#include "qsrpict/sparse_ambient.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/guide.h"
#include "rtrace_core/options.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace {

const char* const kTool = "qsrpict";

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
    std::vector<std::string> scenes;
    std::string command_line;
};

[[noreturn]] void usage_error(const std::string& what) { throw rt::user_error(what); }

bool file_exists(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}


const char* kFeatures =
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

std::string now_header(const char* var, bool gmt) {
    std::time_t t = std::time(nullptr);
    std::tm tmv;
    if (gmt) gmtime_r(&t, &tmv);
    else localtime_r(&t, &tmv);
    char buf[64];
    std::strftime(buf, sizeof(buf), "%Y:%m:%d %H:%M:%S", &tmv);
    return std::string(var) + " " + buf;
}

// The header line that carries a selective render's rays and time, reserved blank and filled in.
const char* const kStatsKey = "RENDER_STATS= ";
constexpr size_t kStatsWidth = 100;

// Fills the reserved RENDER_STATS= line of the picture written at offset `base` of fd. The line's
// place follows from the header as PictureWriter writes it; the reserved blanks are checked first,
// so a file that is not what we wrote is left alone.
void patch_stats_line(int fd, off_t base, const rt::PictureHeader& h, const std::string& text) {
    off_t off = base + static_cast<off_t>(std::strlen("#?RADIANCE\n"));
    const std::string blank = kStatsKey + std::string(kStatsWidth, ' ');
    for (const std::string& line : h.lines) {
        if (line.rfind("FORMAT=", 0) == 0) continue;
        if (line == blank) break;
        off += static_cast<off_t>(line.size() + 1);
    }
    std::string seen(blank.size(), '\0');
    if (::pread(fd, &seen[0], seen.size(), off) != static_cast<ssize_t>(seen.size()) || seen != blank) return;
    std::string filled = text.substr(0, kStatsWidth);
    filled.resize(kStatsWidth, ' ');
    const size_t key = std::strlen(kStatsKey);
    if (::pwrite(fd, filled.data(), filled.size(), off + static_cast<off_t>(key)) != static_cast<ssize_t>(filled.size()))
        throw rt::system_error(std::string(kTool) + ": cannot complete the header");
}

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string hostname() {
    char h[256] = "localhost";
    gethostname(h, sizeof(h) - 1);
    return h;
}

double cpu_seconds() {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

// -Eq and -Ep: the plan's leaves (or blocks) and its traced pixels.
void write_plan_pictures(const Options& o, const qsr::Plan& plan, int xres, int yres) {
    if (!o.sel.quadtree_image.empty())
        rt::write_image_file(o.sel.quadtree_image, xres, yres, 1, qsr::quadtree_picture(plan), o.command_line);
    if (!o.sel.samples_image.empty())
        rt::write_image_file(o.sel.samples_image, xres, yres, 1, qsr::samples_picture(plan), o.command_line);
}

int run(int argc, char** argv) {
    const auto t_start = std::chrono::steady_clock::now();
    bool done = false;
    Options o = parse(rt::expand_option_args(argc, argv), done);
    if (done) return 0;
    if (!o.error_file.empty()) {
        if (!std::freopen(o.error_file.c_str(), "a", stderr))
            throw rt::system_error("cannot open error file \"" + o.error_file + "\"");
    }
    // With -Er and -Ec another renderer traces: the scene files may be given (the same command line
    // serves both ends of the pipe) but are not read.
    const bool external = !o.rays_out.empty() || !o.colours_in.empty();
    if (o.scenes.empty() && !external)
        usage_error(std::string(kTool) + ": no scene file given (qsrpict reads .rad scene files, or - for stdin)");
    for (auto& f : o.scenes) {
        if (f == "-" || external) continue;
        std::ifstream in(f, std::ios::binary);
        if (!in) throw rt::system_error(std::string(kTool) + ": cannot open scene file \"" + f + "\"");
    }
    // Check the options against each other before any work.
    if (std::string err = o.pic.view.setup(); !err.empty()) usage_error(std::string(kTool) + ": " + err);
    if (!o.output.empty() && file_exists(o.output) && !(o.recover_in_place && o.recover == o.output))
        usage_error(std::string(kTool) + ": output file \"" + o.output + "\" exists (qsrpict never overwrites)");
    if (o.recover_in_place && !o.output.empty() && o.output != o.recover)
        usage_error(std::string(kTool) + ": -ro recovers into its own file; do not also give -o");
    const bool selective = !o.sel.guide.empty();
    if (!selective && (o.sel.any_given || !o.sel.quadtree_image.empty() || !o.sel.samples_image.empty()))
        usage_error(std::string(kTool) + ": the -E* options need a guide (-E file)");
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
    if (o.rays_out != "" && o.rays_out != "-" && file_exists(o.rays_out))
        usage_error(std::string(kTool) + ": output file \"" + o.rays_out + "\" exists (qsrpict never overwrites)");
    for (const std::string& f : {o.sel.quadtree_image, o.sel.samples_image}) {
        if (f.empty()) continue;
        if (file_exists(f))
            usage_error(std::string(kTool) + ": output file \"" + f + "\" exists (qsrpict never overwrites)");
        rt::check_image_name(f);
    }

    int xres = o.pic.xres, yres = o.pic.yres;
    double pa = o.pic.pa;
    rt::normaspect(o.pic.view.aspect(), pa, xres, yres);
    if (xres <= 0 || yres <= 0) usage_error(std::string(kTool) + ": resolution too small for this view");

    // The guide must line up with the picture pixel for pixel: no resampling behind the user's back.
    rt::Guide guide;
    if (selective) {
        guide = rt::read_guide(o.sel.guide);
        if (guide.width != xres || guide.height != yres)
            usage_error(o.sel.guide + ": guide is " + std::to_string(guide.width) + "x" +
                        std::to_string(guide.height) + ", picture is " + std::to_string(xres) + "x" +
                        std::to_string(yres));
    }

    // Recovery: the finished scanlines of an interrupted picture are kept.
    rt::Picture old;
    int first_row = 0;
    if (!o.recover.empty()) {
        old = rt::read_picture_file(o.recover, true);
        if (old.width != xres || old.height != yres)
            usage_error(std::string(kTool) + ": " + o.recover + ": picture is " + std::to_string(old.width) + "x" +
                        std::to_string(old.height) + ", this render is " + std::to_string(xres) + "x" +
                        std::to_string(yres));
        first_row = old.rows_read;
        if (selective && old.header.is_sparse() != (o.sel.mode == qsr::Mode::Quadtree))
            usage_error(std::string(kTool) + ": " + o.recover + ": not a picture of the " +
                        qsr::mode_name(o.sel.mode) + " mode");
    }

    rt::SceneReadOptions so;
    so.tools_dir = rt::executable_dir();
    rt::Scene scene = external ? rt::Scene() : rt::read_scene(o.scenes, so);
    if (external) o.render.af.clear(); // the ambient file belongs to the renderer that traces
    if (o.warnings)
        for (auto& w : scene.warnings) std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
    rt::Renderer ren(scene, o.render);
    if (o.warnings)
        for (auto& w : ren.ambient().warnings()) std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());

    rt::FrameOptions fo;
    fo.xres = xres;
    fo.yres = yres;
    fo.pj = o.pic.pj;
    fo.ps = o.pic.ps;
    fo.pt = o.pic.pt;
    fo.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    fo.seed = o.render.uncorrelated ? static_cast<uint64_t>(std::time(nullptr)) ^ (static_cast<uint64_t>(getpid()) << 32) : 0;
    // The corners mode is rpict's -ps plan with the quadtree's largest leaf as its grid, the guide
    // splitting every cell that holds an edge (corners included) down to -En, and -Ed as -pt.
    const bool corners = selective && o.sel.mode == qsr::Mode::Corners; // never external (above)
    std::unique_ptr<rt::EdgeCount> corner_edges;
    rt::FrameRecord corner_record;
    if (corners) {
        corner_edges = std::make_unique<rt::EdgeCount>(guide, o.sel.qt.threshold);
        const int min_cell = o.sel.qt.min_leaf;
        fo.ps = o.sel.qt.max_leaf;
        fo.pt = o.sel.refine;
        fo.contrast = o.sel.refine > 0;
        fo.split = [&edges = *corner_edges, min_cell](int xa, int ra, int xb, int rb) {
            return (xb - xa > min_cell || rb - ra > min_cell) && edges.any(xa, ra, xb + 1, rb + 1);
        };
    }
    rt::FrameRenderer frame(ren, o.pic.view, fo);
    if (corners) frame.record(&corner_record);

    qsr::Plan plan;
    qsr::SampleHook* hook = nullptr;
    const auto t_plan = std::chrono::steady_clock::now();
    if (selective) plan = qsr::make_plan(guide, o.sel, o.pic.pj, fo.seed);
    // Sparse samples and the ambient cache: anchors first (sparse_ambient.h); and with -t, the
    // time in the ambient calculation. Either wraps a new ambient calculation in place of the
    // renderer's own, which goes first (one -af file open at a time).
    const bool anchored = selective && !external && plan.mode == qsr::Mode::Quadtree && o.sel.anchors > 0 &&
                          qsr::SparseAmbient::applies(o.render);
    qsr::TimedAmbient* timer = nullptr;
    if (anchored || o.report_interval > 0) {
        ren.set_ambient(nullptr);
        std::unique_ptr<rt::Ambient> amb = rt::make_ambient(ren);
        if (anchored) {
            qsr::choose_anchors(plan, o.sel.anchors);
            auto sa = std::make_unique<qsr::SparseAmbient>(ren, std::move(amb), xres, yres, o.sel.anchors);
            hook = sa.get();
            amb = std::move(sa);
        }
        if (o.report_interval > 0) {
            auto ta = std::make_unique<qsr::TimedAmbient>(ren, std::move(amb));
            timer = ta.get();
            amb = std::move(ta);
        }
        ren.set_ambient(std::move(amb));
    }
    const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_plan).count();
    const uint64_t npix = static_cast<uint64_t>(xres) * yres;
    // -Ed: every sample is traced now, before the header (which holds the refined sample count).
    const uint64_t planned_samples = plan.samples;
    double refine_s = 0, refine_cpu = 0;
    if (selective && !external && o.sel.refine > 0 && !corners) {
        const auto t_ref = std::chrono::steady_clock::now();
        const double c_ref = cpu_seconds();
        qsr::refine_plan(frame, plan, o.sel.refine, o.sel.qt.min_leaf, o.pic.pj, fo.seed, fo.threads, hook);
        refine_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ref).count();
        refine_cpu = cpu_seconds() - c_ref;
    }
    if (!o.rays_out.empty()) {
        // The rays instead of a picture (external.h); the plan's pictures as in a render.
        std::ofstream rf;
        if (o.rays_out != "-") {
            int fd = ::open(o.rays_out.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
            if (fd < 0) throw rt::system_error(std::string(kTool) + ": cannot create \"" + o.rays_out + "\"");
            ::close(fd);
            rf.open(o.rays_out, std::ios::binary | std::ios::trunc);
        }
        std::ostream& ro = o.rays_out == "-" ? std::cout : rf;
        qsr::write_plan_rays(ro, plan, o.pic.view);
        ro.flush();
        if (!ro) throw rt::system_error(std::string(kTool) + ": cannot write rays to \"" + o.rays_out + "\"");
        write_plan_pictures(o, plan, xres, yres);
        if (o.report_interval > 0)
            std::fprintf(stderr, "%s: %s plan from %s: %llu rays written%s\n", kTool, qsr::mode_name(plan.mode),
                         o.sel.guide.c_str(), static_cast<unsigned long long>(plan.samples),
                         qsr::rays_need_limit(o.pic.view) ? " (aft clipping: trace them with rtrace -ld)" : "");
        return 0;
    }
    // The other renderer's colours, all read and checked before any output is made.
    std::vector<float> colours;
    if (!o.colours_in.empty()) {
        std::ifstream cf;
        if (o.colours_in != "-") {
            cf.open(o.colours_in);
            if (!cf) throw rt::system_error(std::string(kTool) + ": cannot open colours \"" + o.colours_in + "\"");
        }
        colours = qsr::read_plan_colours(o.colours_in == "-" ? std::cin : cf,
                                         o.colours_in == "-" ? "<stdin>" : o.colours_in, plan.samples);
    }

    rt::PictureHeader header;
    if (!o.recover.empty()) {
        header = old.header;
        header.lines.push_back(o.command_line);
    } else {
        header.lines.push_back(o.command_line);
        header.lines.push_back(std::string("SOFTWARE= qsr ") + QSR_VERSION + " qsrpict (RADIANCE 6.1 compatible)");
        header.lines.push_back("VIEW=" + o.pic.view.str());
        if (pa < 0.995 || pa > 1.005) {
            char b[64];
            std::snprintf(b, sizeof(b), "PIXASPECT=%f", pa);
            header.lines.push_back(b);
        }
        header.lines.push_back(now_header("CAPDATE=", false));
        header.lines.push_back(now_header("GMT=", true));
        header.lines.push_back("PRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333");
        if (selective) {
            char b[256];
            std::string name = o.sel.guide; // one header line, whatever the file is called
            std::replace(name.begin(), name.end(), '\n', ' ');
            header.lines.push_back("GUIDE= " + name);
            if (o.sel.mode == qsr::Mode::Quadtree) {
                char ed[64] = "";
                if (o.sel.refine > 0) std::snprintf(ed, sizeof ed, " -Ed %g", o.sel.refine);
                std::snprintf(b, sizeof b, "SAMPLING= quadtree -Et %g -En %d -Ex %d%s%s", o.sel.qt.threshold,
                              o.sel.qt.min_leaf, o.sel.qt.max_leaf,
                              anchored ? (" -Ea " + std::to_string(o.sel.anchors)).c_str() : "", ed);
            } else if (o.sel.mode == qsr::Mode::Adaptive) {
                std::snprintf(b, sizeof b, "SAMPLING= adaptive -Et %g (4x4 blocks)", o.sel.qt.threshold);
            } else if (o.sel.mode == qsr::Mode::Corners) {
                char ed[64] = "";
                if (o.sel.refine > 0) std::snprintf(ed, sizeof ed, " -Ed %g", o.sel.refine);
                std::snprintf(b, sizeof b, "SAMPLING= corners -Et %g -En %d -Ex %d%s", o.sel.qt.threshold,
                              o.sel.qt.min_leaf, o.sel.qt.max_leaf, ed);
            } else
                std::snprintf(b, sizeof b, "SAMPLING= full");
            header.lines.push_back(b);
            // The corners mode decides what it traces as it goes (its chunks' borders, -Ed): the
            // count is in RENDER_STATS.
            if (!corners) {
                header.lines.push_back(std::string(plan.sparse() ? "SAMPLED_PIXELS= " : "TRACED_PIXELS= ") +
                                       std::to_string(plan.samples));
                std::snprintf(b, sizeof b, "SAMPLED_FRACTION= %.4f", plan.fraction());
                header.lines.push_back(b);
            }
        }
    }

    // A fresh selective picture written to a file gets its rays and time in the header: the line is
    // reserved now, blank, and filled in place when the render is done. A pipe cannot be rewritten,
    // so a streamed picture carries the plan's lines only (the -t report has the rest).
    int patch_fd = -1;
    off_t patch_base = 0;
    if (selective && o.recover.empty()) {
        struct stat st;
        if (!o.output.empty()) {
            patch_fd = -2; // opened below, once the file exists
        } else if (::fstat(1, &st) == 0 && S_ISREG(st.st_mode) && !(::fcntl(1, F_GETFL) & O_APPEND)) {
            patch_fd = 1;
            patch_base = ::lseek(1, 0, SEEK_CUR);
            if (patch_base < 0) patch_fd = -1;
        }
        if (patch_fd != -1) header.lines.push_back(kStatsKey + std::string(kStatsWidth, ' '));
    }

    // Output: stdout, a new file (-o, never clobbered), or the recovered file replaced when done.
    std::ofstream fout;
    std::string tmp_path;
    std::ostream* out = &std::cout;
    if (o.recover_in_place) {
        tmp_path = o.recover + ".qsrpict-" + std::to_string(getpid());
        fout.open(tmp_path, std::ios::binary | std::ios::trunc);
        if (!fout) throw rt::system_error(std::string(kTool) + ": cannot write \"" + tmp_path + "\"");
        out = &fout;
    } else if (!o.output.empty()) {
        int fd = ::open(o.output.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
        if (fd < 0) throw rt::system_error(std::string(kTool) + ": cannot create output \"" + o.output + "\"");
        ::close(fd);
        fout.open(o.output, std::ios::binary | std::ios::trunc);
        out = &fout;
    }
    std::ios::sync_with_stdio(false);
    rt::PictureWriter writer(*out, header, xres, yres);
    for (int r = 0; r < first_row; ++r)
        writer.write_row(old.px(0, r), old.sampled.empty() ? nullptr : &old.sampled[static_cast<size_t>(r) * xres]);
    out->flush();
    if (!corners) write_plan_pictures(o, plan, xres, yres);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGHUP, on_signal);

    auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    std::atomic<bool> finished{false};
    qsr::PlanProgress plan_progress;
    auto report = [&](bool final_) {
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        double u = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6, s = ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
        double done_rows = selective && !corners ? plan_progress.rows_done.load() : frame.progress() * yres;
        double pct = final_ ? 100.0 : 100.0 * (first_row + done_rows) / yres;
        std::fprintf(stderr, "%s: %llu rays, %4.2f%% after %.3fu %.3fs %.3fr hours on %s (PID %d)\n", kTool,
                     static_cast<unsigned long long>(ren.stats().rays.load()), std::min(pct, 100.0), u / 3600, s / 3600,
                     elapsed / 3600, hostname().c_str(), static_cast<int>(getpid()));
    };
    std::thread reporter;
    if (o.report_interval > 0) {
        std::fprintf(stderr, "%s: %s; %dx%d, %d threads\n", kTool, ren.engaged().c_str(), xres, yres, fo.threads);
        if (selective && !corners)
            std::fprintf(stderr, "%s: %s plan from %s: %llu samples, %.2f%% of %llu pixels, %.3f s\n", kTool,
                         qsr::mode_name(plan.mode), o.sel.guide.c_str(), static_cast<unsigned long long>(planned_samples),
                         100.0 * planned_samples / static_cast<double>(npix), static_cast<unsigned long long>(npix), plan_s);
        if (selective && o.sel.refine > 0 && !corners)
            std::fprintf(stderr, "%s: -Ed %g: %d passes added %llu samples where neighbours differ: %llu samples, "
                         "%.2f%% of pixels, traced in %.3f s\n", kTool, o.sel.refine, plan.refine_passes,
                         static_cast<unsigned long long>(plan.refined_samples),
                         static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), refine_s);
        reporter = std::thread([&] {
            auto next = std::chrono::steady_clock::now();
            while (!finished.load()) {
                next += std::chrono::milliseconds(static_cast<long>(o.report_interval * 1000));
                while (!finished.load() && std::chrono::steady_clock::now() < next)
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
                if (!finished.load()) report(false);
            }
        });
    }
    try {
        if (!o.colours_in.empty())
            qsr::emit_plan_colours(plan, colours, first_row, [&](int, const float* rgb, const uint8_t* sampled) {
                writer.write_row(rgb, sampled);
                out->flush();
            });
        else if (selective && !corners)
            qsr::render_plan(frame, plan, fo.threads, first_row, [&](int, const float* rgb, const uint8_t* sampled) {
                writer.write_row(rgb, sampled);
                out->flush();
            }, &g_stop, &plan_progress, hook);
        else
            frame.render(first_row, [&](int, const float* rgb) {
                writer.write_row(rgb);
                out->flush();
            }, &g_stop);
    } catch (...) {
        finished = true;
        if (reporter.joinable()) reporter.join();
        throw;
    }
    finished = true;
    if (reporter.joinable()) reporter.join();
    ren.ambient().finish(); // -af: the last records, also when interrupted
    out->flush();
    if (!*out) throw rt::system_error(std::string(kTool) + ": write error");
    if (g_stop.load()) {
        std::fprintf(stderr, "%s: interrupted after %d of %d scanlines; recover with -ro or -r\n", kTool,
                     writer.rows_written(), yres);
        if (o.recover_in_place) {
            fout.close();
            std::remove(tmp_path.c_str());
        }
        return 3;
    }
    if (o.recover_in_place) {
        fout.close();
        if (std::rename(tmp_path.c_str(), o.recover.c_str()) != 0)
            throw rt::system_error(std::string(kTool) + ": cannot replace \"" + o.recover + "\"");
    }
    if (corners) { // what was traced is known now
        plan.samples = frame.pixels_traced();
        plan.sampled = corner_record.traced;
        plan.adaptive.cells = corner_record.cells;
        plan.adaptive.traced = corner_record.traced;
        write_plan_pictures(o, plan, xres, yres);
    }
    const auto t_end = std::chrono::steady_clock::now();
    const double render_s = std::chrono::duration<double>(t_end - t0).count() + refine_s;
    const double render_cpu = cpu_seconds() - cpu0 + refine_cpu;
    const double wall = std::chrono::duration<double>(t_end - t_start).count();
    char stats[256] = "";
    if (!o.colours_in.empty()) {
        std::snprintf(stats, sizeof stats, "%llu samples (%.2f%% of pixels) traced by another renderer (-Ec), %.3f s",
                      static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), wall);
    } else if (selective) {
        std::snprintf(stats, sizeof stats, "%llu rays, %llu samples (%.2f%% of pixels), %.3f s",
                      static_cast<unsigned long long>(ren.stats().rays.load()),
                      static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), wall);
    }
    if (patch_fd != -1) {
        if (!o.output.empty()) fout.close();
        // Standard output redirected to a file is usually write-only: reopen it to read the
        // placeholder back before writing over it (left blank where that is not possible).
        std::cout.flush();
        int fd = ::open(patch_fd == 1 ? "/proc/self/fd/1" : o.output.c_str(), O_RDWR);
        if (fd < 0 && patch_fd != 1)
            throw rt::system_error(std::string(kTool) + ": cannot reopen \"" + o.output + "\"");
        if (fd >= 0) {
            patch_stats_line(fd, patch_base, header, stats);
            ::close(fd);
        }
    }
    if (o.report_interval > 0) {
        report(true);
        if (selective) std::fprintf(stderr, "%s: %s: %s\n", kTool, qsr::mode_name(plan.mode), stats);
        else
            std::fprintf(stderr, "%s: -ps %d: %llu pixels traced (%.2f%% of pixels), the rest interpolated\n", kTool,
                         fo.ps, static_cast<unsigned long long>(frame.pixels_traced()),
                         100.0 * frame.pixels_traced() / (static_cast<double>(xres) * yres));
        if (ren.ambient().records())
            std::fprintf(stderr, "%s: %s\n", kTool, ren.ambient().report().c_str());
        // Where the time went. Thread time is the render's wall time on every thread; the ambient
        // share is what its outermost calls took (their rays' own direct light included).
        const double thread_s = render_s * fo.threads;
        const double amb = timer ? timer->seconds() : 0;
        std::fprintf(stderr,
                     "%s: time %.3f s: start-up %.3f s (scene, guide, plan %.3f s), render %.3f s on %d "
                     "threads = %.3f thread-s: ambient %.3f (%.0f%%), direct and the rest of tracing "
                     "%.3f (%.0f%%); %.3f s CPU; rays: %llu primary, %llu shadow, %llu in all\n",
                     kTool, wall, wall - render_s, plan_s, render_s, fo.threads, thread_s, amb,
                     thread_s > 0 ? 100 * amb / thread_s : 0.0, thread_s - amb,
                     thread_s > 0 ? 100 * (thread_s - amb) / thread_s : 0.0, render_cpu,
                     static_cast<unsigned long long>(ren.stats().primary_rays.load()),
                     static_cast<unsigned long long>(ren.stats().shadow_rays.load()),
                     static_cast<unsigned long long>(ren.stats().rays.load()));
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
