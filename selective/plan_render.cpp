// plan_render.cpp: a selective plan's rendering in row units split into chunks on a thread pool
// (FrameRenderer::run_chunks: rows handed out in order as soon as they are final, and the same
// picture for every thread count).
#include "selective/plan_render.h"

#include <algorithm>

namespace qsr {

namespace {

int chunks_across(int width) { return (width + rt::kChunkWidth - 1) / rt::kChunkWidth; }

// Traces one sample (told to the hook around it) into rgb, 3 floats per pixel of a width-W picture.
void trace_sample(const rt::FrameRenderer& frame, const rt::Sample& s, bool first, int W, SampleHook* hook,
                  std::vector<float>& rgb) {
    if (hook) hook->begin(s, first);
    const rt::Color c = frame.trace_point(s.px, s.py, s.seed);
    if (hook) hook->end();
    float* px = &rgb[3 * (static_cast<size_t>(s.row) * W + s.x)];
    px[0] = static_cast<float>(c.r);
    px[1] = static_cast<float>(c.g);
    px[2] = static_cast<float>(c.b);
}

} // namespace

void render_plan(const rt::FrameRenderer& frame, const Plan& plan, int threads, int first_row,
                 const std::function<void(int, const float*, const uint8_t*)>& emit,
                 const std::atomic<bool>* stop, PlanProgress* progress, SampleHook* hook) {
    const int W = plan.width, H = plan.height;
    if (first_row >= H) return;
    if (!plan.traced_rgb.empty()) { // refine_plan traced it all
        for (int r = first_row; r < H && !(stop && stop->load()); ++r) {
            emit(r, &plan.traced_rgb[3 * static_cast<size_t>(r) * W],
                 plan.sparse() ? &plan.sampled[static_cast<size_t>(r) * W] : nullptr);
            if (progress) progress->rows_done.fetch_add(1);
        }
        return;
    }
    const size_t nu = plan.unit_samples.size();
    // Rows before first_row are already in the output; the adaptive mode also retraces the unit
    // above, whose corner row the first rows may be interpolated from.
    size_t u0 = unit_of(plan, first_row);
    if (plan.needs_next() && u0 > 0) --u0;
    std::vector<float> rgb(static_cast<size_t>(3) * W * H, 0.0f);
    const int waves = static_cast<int>(nu - u0), per_wave = chunks_across(W);
    auto trace = [&](const rt::Sample& s, bool first) { trace_sample(frame, s, first, W, hook, rgb); };
    // A chunk: its unit's samples in its span of columns, in the unit's order. Each pass traces
    // its own chunks, so the second sees everything the first made.
    auto chunk = [&](int w, int k, bool first_pass) {
        const size_t u = u0 + static_cast<size_t>(w);
        const auto& ss = plan.unit_samples[u];
        for (size_t i = 0; i < ss.size(); ++i) {
            if (ss[i].x / rt::kChunkWidth != k) continue;
            const bool first = !plan.unit_first.empty() && plan.unit_first[u][i];
            if (first == first_pass) trace(ss[i], first);
        }
    };
    frame.warm_up(threads); // -ab 2 and up: secondary bounces' records first (frame.h)
    if (!plan.unit_first.empty()) // the first pass: every unit's first samples, before any row is out
        frame.run_chunks(waves, per_wave, threads, [&](int w, int k) { chunk(w, k, true); }, nullptr, stop);
    const auto& ap = plan.adaptive;
    auto emit_unit = [&](size_t u) {
        for (int r = std::max(plan.unit_row[u], first_row); r < plan.unit_row[u + 1]; ++r) {
            float* row = &rgb[3 * static_cast<size_t>(r) * W];
            if (plan.interpolated()) ap.fill_row(r, rgb.data(), row);
            emit(r, row, plan.sparse() ? &plan.sampled[static_cast<size_t>(r) * W] : nullptr);
            if (progress) progress->rows_done.fetch_add(1);
        }
    };
    // A unit's rows go out once it is traced; the adaptive mode's once the next is too.
    int done = 0;
    frame.run_chunks(waves, per_wave, threads, [&](int w, int k) { chunk(w, k, false); },
                     [&](int w) {
                         ++done;
                         const size_t u = u0 + static_cast<size_t>(w);
                         if (!plan.needs_next())
                             emit_unit(u);
                         else if (u > u0)
                             emit_unit(u - 1);
                     },
                     stop);
    if (plan.needs_next() && done == waves && !(stop && stop->load())) emit_unit(nu - 1);
}

void trace_samples(const rt::FrameRenderer& frame, const std::vector<rt::Sample>& samples, int W, int H,
                   int threads, SampleHook* hook, std::vector<float>& rgb) {
    const int per_wave = chunks_across(W), waves = (H + kUnitRows - 1) / kUnitRows;
    std::vector<std::vector<size_t>> in(static_cast<size_t>(waves) * per_wave);
    for (size_t i = 0; i < samples.size(); ++i)
        in[static_cast<size_t>(samples[i].row / kUnitRows) * per_wave + samples[i].x / rt::kChunkWidth].push_back(i);
    frame.run_chunks(waves, per_wave, threads, [&](int w, int k) {
        for (size_t i : in[static_cast<size_t>(w) * per_wave + k]) trace_sample(frame, samples[i], false, W, hook, rgb);
    }, nullptr, nullptr);
}


} // namespace qsr
