// report.h: qsrpict's -t reports on stderr and the time accounting behind them: what the render
// engages, the plan, a progress line every N seconds from a thread of its own, and at the end
// the samples traced and where the time went.
#pragma once
#include "qsrpict/options.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/render.h"
#include "selective/plan.h"
#include "selective/timed_ambient.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace qsrpict {

// User and system CPU time of the process so far.
double cpu_seconds();

// Wall-clock and CPU time since it was made.
struct Stopwatch {
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    double cpu0 = cpu_seconds();
    double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
    double cpu() const { return cpu_seconds() - cpu0; }
};

// Where a run's time goes: from the start to the end, the plan's share, -Ed's tracing (which
// counts as rendering) and the render itself.
struct Times {
    Stopwatch run;                 // from the start of the run
    double plan_s = 0;             // the plan and the ambient calculation's set-up
    double refine_s = 0, refine_cpu = 0;
    double guide_s = 0, guide_cpu = 0; // -Eg: the guide traced (part of the start-up)
    uint64_t guide_rays = 0, guide_primary = 0;
    Stopwatch render;              // restarted by render_begun()
    double wall = 0, render_s = 0, render_cpu = 0; // set by render_ended()
    void render_begun() { render = Stopwatch(); }
    void render_ended();
};

// Calls tick() every `interval` seconds from a thread of its own until stop() (no thread when
// interval is not above 0).
class Reporter {
  public:
    Reporter(double interval, std::function<void()> tick);
    ~Reporter() { stop(); }
    void stop();

  private:
    std::atomic<bool> finished_{false};
    std::thread thread_;
};

// rpict's progress line: rays so far, the share of the picture done, user, system and real hours.
void progress_line(const rt::Renderer& ren, double percent, double elapsed);

// The lines before the render: what it engages, its size and threads; the selective plan
// (`planned`: its samples before -Ed) and what -Ed added. plan: null when not selective.
void report_start(const Options& o, const rt::Renderer& ren, const rt::FrameOptions& fo, const qsr::Plan* plan,
                  bool corners, uint64_t planned, const Times& t);

// The lines after it: the samples traced (`stats`: the RENDER_STATS text of a selective render),
// the ambient cache's report, and where the time went.
void report_end(const Options& o, const rt::Renderer& ren, const rt::FrameRenderer& frame,
                const rt::FrameOptions& fo, const qsr::Plan* plan, const std::string& stats,
                const qsr::TimedAmbient* timer, const Times& t);

} // namespace qsrpict
