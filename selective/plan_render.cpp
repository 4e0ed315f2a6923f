// plan_render.cpp: a selective plan's rendering in row units split into chunks on a thread pool
// (FrameRenderer::run_chunks: rows handed out in order as soon as they are final, and the same
// picture for every thread count).
#include "selective/plan_render.h"

#include "selective/plan_stream.h"
#include "rtrace_core/spill_file.h"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>

namespace qsr {

namespace {

int chunks_across(int width) { return (width + rt::kChunkWidth - 1) / rt::kChunkWidth; }

// Traces one sample (told to the hook around it) into px, its pixel's 3 floats.
void trace_sample(const rt::FrameRenderer& frame, const rt::Sample& s, bool first, SampleHook* hook, float* px) {
    if (hook) hook->begin(s, first);
    const rt::Color c = frame.trace_point(s.px, s.py, s.seed);
    if (hook) hook->end();
    px[0] = static_cast<float>(c.r);
    px[1] = static_cast<float>(c.g);
    px[2] = static_cast<float>(c.b);
}

// Traces one sample into rgb, 3 floats per pixel of a width-W picture.
void trace_sample(const rt::FrameRenderer& frame, const rt::Sample& s, bool first, int W, SampleHook* hook,
                  std::vector<float>& rgb) {
    trace_sample(frame, s, first, hook, &rgb[3 * (static_cast<size_t>(s.row) * W + s.x)]);
}

// The picture's rows while they are in flight: made when the first sample lands in one, dropped
// once written out (and no longer a corner row of one still to write), so that memory holds the
// units being traced, not the whole picture.
class RowStore {
  public:
    explicit RowStore(int width) : width_(width) {}
    float* row(int r) {
        std::lock_guard<std::mutex> lk(mu_);
        std::vector<float>& v = rows_[r];
        if (v.empty()) v.assign(3 * static_cast<size_t>(width_), 0.0f);
        return v.data(); // a map's nodes stay put while others come and go
    }
    void drop_below(int r) {
        std::lock_guard<std::mutex> lk(mu_);
        rows_.erase(rows_.begin(), rows_.lower_bound(r));
    }

  private:
    int width_;
    std::mutex mu_;
    std::map<int, std::vector<float>> rows_;
};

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
    WholeUnits units(plan);
    render_units(frame, units, threads, first_row, emit, stop, progress, hook);
}

void render_units(const rt::FrameRenderer& frame, UnitSource& src, int threads, int first_row,
                  const std::function<void(int, const float*, const uint8_t*)>& emit,
                  const std::atomic<bool>* stop, PlanProgress* progress, SampleHook* hook) {
    const Plan& plan = src.plan();
    const int W = plan.width, H = plan.height;
    if (first_row >= H) return;
    const size_t nu = src.units();
    // Rows before first_row are already in the output; the adaptive mode also retraces the unit
    // above, whose corner row the first rows may be interpolated from.
    size_t u0 = src.unit_of(first_row);
    if (plan.needs_next() && u0 > 0) --u0;
    RowStore rows(W);
    const int waves = static_cast<int>(nu - u0), per_wave = chunks_across(W);
    // A chunk: its unit's samples in its span of columns, in the unit's order, but those the
    // first pass traced (first_chunk, below). Each pass traces its own chunks, so the second sees
    // every record the first made.
    auto chunk = [&](int w, int k) {
        const PlanUnit& pu = src.unit(u0 + static_cast<size_t>(w));
        const auto& ss = pu.samples;
        for (size_t i = 0; i < ss.size(); ++i) {
            if (ss[i].x / rt::kChunkWidth != k || (!pu.first.empty() && pu.first[i])) continue;
            trace_sample(frame, ss[i], false, hook, rows.row(ss[i].row) + 3 * static_cast<size_t>(ss[i].x));
        }
    };
    // The first pass's colours by unit, 3 floats per first sample in the unit's order: in memory
    // while the unit is traced, then in a temporary file until the unit is written (in the same
    // order), since the anchors of the whole picture are traced before its first row is out.
    // (Each first sample's place among them, while its unit is traced.)
    struct FirstColours {
        std::vector<float> rgb;
        std::vector<uint32_t> rank;
    };
    std::map<size_t, FirstColours> first_rgb; // by wave
    std::unique_ptr<rt::SpillFile> first_file;
    if (src.has_first()) first_file = std::make_unique<rt::SpillFile>("first pass's colours");
    uint64_t first_read = 0; // where the next unit's colours start in it
    std::mutex first_mu;
    auto first_chunk = [&](int w, int k) {
        const PlanUnit& pu = src.unit(u0 + static_cast<size_t>(w));
        if (pu.first.empty()) return;
        FirstColours* fc;
        {
            std::lock_guard<std::mutex> lk(first_mu);
            fc = &first_rgb[static_cast<size_t>(w)]; // a map's nodes stay put
            if (fc->rank.empty()) {
                fc->rank.resize(pu.samples.size());
                uint32_t n = 0;
                for (size_t i = 0; i < fc->rank.size(); ++i) fc->rank[i] = n, n += pu.first[i];
                fc->rgb.assign(3 * static_cast<size_t>(n), 0.0f);
            }
        }
        const auto& ss = pu.samples;
        for (size_t i = 0; i < ss.size(); ++i)
            if (pu.first[i] && ss[i].x / rt::kChunkWidth == k)
                trace_sample(frame, ss[i], true, hook, &fc->rgb[3 * static_cast<size_t>(fc->rank[i])]);
    };
    frame.warm_up(threads); // -ab 2 and up: secondary bounces' records first (frame.h)
    if (src.has_first()) { // the first pass: every unit's first samples, before any row is out
        src.begin_pass(u0);
        frame.run_chunks(waves, per_wave, threads, first_chunk,
                         [&](int w) {
                             const size_t u = u0 + static_cast<size_t>(w);
                             if (hook) hook->rows_done(true, u + 1 < nu ? src.unit_row(u + 1) : H);
                             src.release_below(u + 1);
                             std::lock_guard<std::mutex> lk(first_mu);
                             if (auto it = first_rgb.find(static_cast<size_t>(w)); it != first_rgb.end()) {
                                 first_file->append(it->second.rgb.data(), it->second.rgb.size() * sizeof(float));
                                 first_rgb.erase(it);
                             }
                         },
                         stop);
    }
    src.begin_pass(u0);
    auto row_at = [&](int r) -> const float* { return rows.row(r); };
    auto emit_unit = [&](size_t u) {
        const PlanUnit& pu = src.unit(u);
        if (first_file && !pu.first.empty()) { // the first pass's samples join their rows
            std::vector<float> c(3 * static_cast<size_t>(std::count(pu.first.begin(), pu.first.end(), 1)));
            first_file->read(first_read, c.data(), c.size() * sizeof(float));
            first_read += c.size() * sizeof(float);
            size_t n = 0;
            for (size_t i = 0; i < pu.samples.size(); ++i)
                if (pu.first[i]) {
                    const rt::Sample& s = pu.samples[i];
                    std::copy(&c[3 * n], &c[3 * n + 3], rows.row(s.row) + 3 * static_cast<size_t>(s.x));
                    ++n;
                }
        }
        for (int r = std::max(pu.row0, first_row); r < pu.row1; ++r) {
            float* row = rows.row(r);
            if (plan.interpolated()) fill_unit_row(pu, W, r, row_at, row);
            emit(r, row, plan.sparse() ? &pu.sampled[static_cast<size_t>(r - pu.row0) * W] : nullptr);
            if (progress) progress->rows_done.fetch_add(1);
        }
        // What the next unit's interpolated pixels read is kept: its cells' top corner rows.
        int keep = pu.row1;
        if (plan.interpolated() && u + 1 < nu) {
            const PlanUnit& next = src.unit(u + 1);
            for (int32_t k : next.owner)
                if (k >= 0) keep = std::min(keep, next.cells[static_cast<size_t>(k)].ra);
        }
        rows.drop_below(keep);
    };
    // A unit's rows go out once it is traced; the adaptive mode's once the next is too.
    int done = 0;
    frame.run_chunks(waves, per_wave, threads, chunk,
                     [&](int w) {
                         ++done;
                         const size_t u = u0 + static_cast<size_t>(w);
                         if (hook) hook->rows_done(false, u + 1 < nu ? src.unit_row(u + 1) : H);
                         if (!plan.needs_next()) {
                             emit_unit(u);
                             src.release_below(u + 1);
                         } else if (u > u0) {
                             emit_unit(u - 1);
                             src.release_below(u);
                         }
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
