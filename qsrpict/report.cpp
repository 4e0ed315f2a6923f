// report.cpp: the -t reports and the time accounting (see report.h).
#include "qsrpict/report.h"

#include <algorithm>
#include <cstdio>
#include <sys/resource.h>
#include <unistd.h>

namespace qsrpict {
namespace {

std::string hostname() {
    char h[256] = "localhost";
    gethostname(h, sizeof(h) - 1);
    return h;
}

} // namespace

double cpu_seconds() {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

void Times::render_ended() {
    const auto t_end = std::chrono::steady_clock::now();
    render_s = std::chrono::duration<double>(t_end - render.t0).count() + refine_s;
    render_cpu = cpu_seconds() - render.cpu0 + refine_cpu;
    wall = std::chrono::duration<double>(t_end - run.t0).count();
}

Reporter::Reporter(double interval, std::function<void()> tick) {
    if (!(interval > 0)) return;
    thread_ = std::thread([this, interval, tick = std::move(tick)] {
        auto next = std::chrono::steady_clock::now();
        while (!finished_.load()) {
            next += std::chrono::milliseconds(static_cast<long>(interval * 1000));
            while (!finished_.load() && std::chrono::steady_clock::now() < next)
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (!finished_.load()) tick();
        }
    });
}

void Reporter::stop() {
    finished_ = true;
    if (thread_.joinable()) thread_.join();
}

void progress_line(const rt::Renderer& ren, double percent, double elapsed) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double u = ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6, s = ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
    std::fprintf(stderr, "%s: %llu rays, %4.2f%% after %.3fu %.3fs %.3fr hours on %s (PID %d)\n", kTool,
                 static_cast<unsigned long long>(ren.stats().rays.load()), std::min(percent, 100.0), u / 3600,
                 s / 3600, elapsed / 3600, hostname().c_str(), static_cast<int>(getpid()));
}

void report_start(const Options& o, const rt::Renderer& ren, const rt::FrameOptions& fo, const qsr::Plan* plan,
                  bool corners, uint64_t planned, const Times& t) {
    const uint64_t npix = static_cast<uint64_t>(fo.xres) * fo.yres;
    std::fprintf(stderr, "%s: %s; %dx%d, %d threads\n", kTool, ren.engaged().c_str(), fo.xres, fo.yres, fo.threads);
    if (plan && !corners)
        std::fprintf(stderr, "%s: %s plan from %s: %llu samples, %.2f%% of %llu pixels, %.3f s\n", kTool,
                     qsr::mode_name(plan->mode), o.sel.guide_name().c_str(), static_cast<unsigned long long>(planned),
                     100.0 * planned / static_cast<double>(npix), static_cast<unsigned long long>(npix), t.plan_s);
    if (plan && o.sel.refine > 0 && !corners)
        std::fprintf(stderr, "%s: -Ed %g: %d passes added %llu samples where neighbours differ: %llu samples, "
                     "%.2f%% of pixels, traced in %.3f s\n", kTool, o.sel.refine, plan->refine_passes,
                     static_cast<unsigned long long>(plan->refined_samples),
                     static_cast<unsigned long long>(plan->samples), 100.0 * plan->fraction(), t.refine_s);
}

void report_end(const Options& o, const rt::Renderer& ren, const rt::FrameRenderer& frame,
                const rt::FrameOptions& fo, const qsr::Plan* plan, const std::string& stats,
                const qsr::TimedAmbient* timer, const Times& t) {
    if (plan) std::fprintf(stderr, "%s: %s: %s\n", kTool, qsr::mode_name(plan->mode), stats.c_str());
    else
        std::fprintf(stderr, "%s: -ps %d: %llu pixels traced (%.2f%% of pixels), the rest interpolated\n", kTool,
                     fo.ps, static_cast<unsigned long long>(frame.pixels_traced()),
                     100.0 * frame.pixels_traced() / (static_cast<double>(fo.xres) * fo.yres));
    if (o.sel.trace_step > 0)
        std::fprintf(stderr, "%s: guide traced every %d pixels: %llu primary rays, %llu rays in all, %.3f s, "
                     "%.3f s CPU (counted in the start-up and the rays below)\n", kTool, o.sel.trace_step,
                     static_cast<unsigned long long>(t.guide_primary), static_cast<unsigned long long>(t.guide_rays),
                     t.guide_s, t.guide_cpu);
    if (ren.ambient().records())
        std::fprintf(stderr, "%s: %s\n", kTool, ren.ambient().report().c_str());
    // Where the time went. Thread time is the render's wall time on every thread; the ambient
    // share is what its outermost calls took (their rays' own direct light included).
    const double thread_s = t.render_s * fo.threads;
    const double amb = timer ? timer->seconds() : 0;
    std::fprintf(stderr,
                 "%s: time %.3f s: start-up %.3f s (scene, guide, plan %.3f s), render %.3f s on %d "
                 "threads = %.3f thread-s: ambient %.3f (%.0f%%), direct and the rest of tracing "
                 "%.3f (%.0f%%); %.3f s CPU; rays: %llu primary, %llu shadow, %llu in all\n",
                 kTool, t.wall, t.wall - t.render_s, t.plan_s, t.render_s, fo.threads, thread_s, amb,
                 thread_s > 0 ? 100 * amb / thread_s : 0.0, thread_s - amb,
                 thread_s > 0 ? 100 * (thread_s - amb) / thread_s : 0.0, t.render_cpu,
                 static_cast<unsigned long long>(ren.stats().primary_rays.load()),
                 static_cast<unsigned long long>(ren.stats().shadow_rays.load()),
                 static_cast<unsigned long long>(ren.stats().rays.load()));
}

} // namespace qsrpict
