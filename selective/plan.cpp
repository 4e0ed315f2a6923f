// selective.cpp: the selective modes' plans, their rendering in row units split into chunks on a
// thread pool (FrameRenderer::run_chunks: rows handed out in order as soon as they are final, and
// the same picture for every thread count), and the quadtree and sample pictures.
#include "selective/plan.h"

#include "rtrace_core/error.h"

#include <algorithm>

namespace qsr {

const char* mode_name(Mode m) {
    switch (m) {
    case Mode::Quadtree: return "quadtree";
    case Mode::Adaptive: return "adaptive";
    case Mode::Corners: return "corners";
    case Mode::Full: return "full";
    }
    return "?";
}

namespace {

// Rows per work unit where the plan has no structure of its own: units are split into chunks of
// rt::kChunkWidth columns, the ambient cache's unit of sharing (FrameRenderer::run_chunks). The
// full mode's units are -ps 1's bands, so that it traces what -ps 1 traces in the same chunks and
// gives the same picture, the cache's values included.
constexpr int kUnitRows = 8, kFullUnitRows = 4;

void even_units(Plan& p, int rows) {
    for (int r = 0; r < p.height; r += rows) p.unit_row.push_back(r);
    p.unit_row.push_back(p.height);
}

int chunks_across(int width) { return (width + rt::kChunkWidth - 1) / rt::kChunkWidth; }

size_t unit_of(const Plan& p, int row) {
    auto it = std::upper_bound(p.unit_row.begin(), p.unit_row.end(), row);
    return static_cast<size_t>(it - p.unit_row.begin()) - 1;
}

// Puts the samples into their units and sorts each unit by pixel, so that the order of tracing is
// a function of the plan alone.
void distribute(Plan& p, std::vector<rt::Sample>&& all) {
    p.unit_samples.assign(p.unit_row.size() - 1, {});
    for (auto& s : all) p.unit_samples[unit_of(p, s.row)].push_back(s);
    for (auto& u : p.unit_samples)
        std::sort(u.begin(), u.end(), [](const rt::Sample& a, const rt::Sample& b) {
            return a.row != b.row ? a.row < b.row : a.x < b.x;
        });
    p.samples = 0;
    for (auto& u : p.unit_samples) p.samples += u.size();
}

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

Plan make_plan(const rt::Guide& g, const SelectiveOptions& o, double pj, uint64_t frame_seed) {
    Plan p;
    p.mode = o.mode;
    p.width = g.width, p.height = g.height;
    const int W = g.width, H = g.height;
    p.sampled.assign(static_cast<size_t>(W) * H, 0);
    // The corners mode plans as it traces (rt::FrameOptions::split): nothing to plan before.
    if (o.mode == Mode::Corners) return p;
    std::vector<rt::Sample> all;
    switch (o.mode) {
    case Mode::Quadtree: {
        p.leaves = rt::quadtree_leaves(g, o.qt);
        all.reserve(p.leaves.size());
        for (const auto& leaf : p.leaves) all.push_back(rt::leaf_sample(leaf, H, pj, frame_seed));
        even_units(p, kUnitRows);
        break;
    }
    case Mode::Corners: break; // (above)
    case Mode::Adaptive: {
        p.adaptive = rt::adaptive_plan(g, o.qt.threshold);
        for (int r = 0; r < H; ++r)
            for (int x = 0; x < W; ++x)
                if (p.adaptive.traced[static_cast<size_t>(r) * W + x])
                    all.push_back(rt::pixel_sample(x, r, H, pj, frame_seed));
        // One unit per band of blocks; the last grid row joins the last band.
        p.unit_row = p.adaptive.grid_rows;
        if (p.unit_row.size() > 1) p.unit_row.pop_back();
        p.unit_row.push_back(H);
        break;
    }
    case Mode::Full: {
        all.reserve(static_cast<size_t>(W) * H);
        for (int r = 0; r < H; ++r)
            for (int x = 0; x < W; ++x) all.push_back(rt::pixel_sample(x, r, H, pj, frame_seed));
        even_units(p, kFullUnitRows);
        break;
    }
    }
    for (const auto& s : all) p.sampled[static_cast<size_t>(s.row) * W + s.x] = 1;
    distribute(p, std::move(all));
    return p;
}

void choose_anchors(Plan& p, int spacing) {
    p.unit_first.clear();
    p.first_samples = 0;
    if (spacing <= 0 || p.mode != Mode::Quadtree) return;
    const int W = p.width, H = p.height;
    const int cw = (W + spacing - 1) / spacing, ch = (H + spacing - 1) / spacing;
    // The size of each sample's leaf, by pixel (a leaf holds exactly one sampled pixel).
    std::vector<int> size(static_cast<size_t>(W) * H, 0);
    for (const auto& l : p.leaves) {
        for (int r = l.row; r < l.row + l.h; ++r)
            for (int x = l.x; x < l.x + l.w; ++x)
                if (p.sampled[static_cast<size_t>(r) * W + x]) size[static_cast<size_t>(r) * W + x] = std::max(l.w, l.h);
    }
    std::vector<int> best(static_cast<size_t>(cw) * ch, 0);
    std::vector<long> pick(best.size(), -1);
    long k = 0;
    // Plan order is unit order, and within a unit by pixel: deterministic.
    for (size_t u = 0; u < p.unit_samples.size(); ++u)
        for (size_t i = 0; i < p.unit_samples[u].size(); ++i, ++k) {
            const rt::Sample& s = p.unit_samples[u][i];
            const size_t c = static_cast<size_t>(s.row / spacing) * cw + s.x / spacing;
            const int sz = size[static_cast<size_t>(s.row) * W + s.x];
            if (sz > best[c]) best[c] = sz, pick[c] = k;
        }
    std::vector<uint8_t> chosen(static_cast<size_t>(k), 0);
    for (long c : pick)
        if (c >= 0) chosen[static_cast<size_t>(c)] = 1;
    p.unit_first.resize(p.unit_samples.size());
    k = 0;
    for (size_t u = 0; u < p.unit_samples.size(); ++u) {
        p.unit_first[u].resize(p.unit_samples[u].size());
        for (size_t i = 0; i < p.unit_samples[u].size(); ++i, ++k) {
            p.unit_first[u][i] = chosen[static_cast<size_t>(k)];
            p.first_samples += chosen[static_cast<size_t>(k)];
        }
    }
}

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

namespace {

// Traces `samples` (sorted by row, then column) into rgb (3 floats per pixel of a W x H
// picture) on `threads` threads, in chunks of rows and columns as render_plan traces a plan.
void trace_all(const rt::FrameRenderer& frame, const std::vector<rt::Sample>& samples, int W, int H, int threads,
               SampleHook* hook, std::vector<float>& rgb) {
    const int per_wave = chunks_across(W), waves = (H + kUnitRows - 1) / kUnitRows;
    std::vector<std::vector<size_t>> in(static_cast<size_t>(waves) * per_wave);
    for (size_t i = 0; i < samples.size(); ++i)
        in[static_cast<size_t>(samples[i].row / kUnitRows) * per_wave + samples[i].x / rt::kChunkWidth].push_back(i);
    frame.run_chunks(waves, per_wave, threads, [&](int w, int k) {
        for (size_t i : in[static_cast<size_t>(w) * per_wave + k]) trace_sample(frame, samples[i], false, W, hook, rgb);
    }, nullptr, nullptr);
}

} // namespace

void refine_plan(const rt::FrameRenderer& frame, Plan& plan, double contrast, int min_leaf, double pj,
                 uint64_t frame_seed, int threads, SampleHook* hook) {
    const int W = plan.width, H = plan.height;
    std::vector<float> rgb(3 * static_cast<size_t>(W) * H, 0.0f);
    // The plan as it is, anchors first: exactly what render_plan would trace.
    render_plan(frame, plan, threads, 0, [&](int r, const float* row, const uint8_t*) {
        std::copy(row, row + 3 * static_cast<size_t>(W), &rgb[3 * static_cast<size_t>(r) * W]);
    }, nullptr, nullptr, hook);
    plan.refined_samples = 0;
    plan.refine_passes = 0;
    if (plan.mode == Mode::Quadtree && contrast > 0) {
        std::vector<rt::Leaf> leaves = plan.leaves;
        std::vector<int32_t> owner(static_cast<size_t>(W) * H);
        for (;;) {
            // Each leaf's sample pixel, and which leaf covers each pixel.
            std::vector<size_t> at(leaves.size());
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                rt::Sample s = rt::leaf_sample(l, H, pj, frame_seed);
                at[i] = static_cast<size_t>(s.row) * W + s.x;
                for (int r = l.row; r < l.row + l.h; ++r)
                    std::fill(&owner[static_cast<size_t>(r) * W + l.x], &owner[static_cast<size_t>(r) * W + l.x + l.w],
                              static_cast<int32_t>(i));
            }
            std::vector<uint8_t> split(leaves.size(), 0);
            auto differs = [&](size_t i, int32_t j) {
                return j >= 0 && static_cast<size_t>(j) != i &&
                       rt::bigdiff(&rgb[3 * at[i]], &rgb[3 * at[static_cast<size_t>(j)]], contrast);
            };
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                if (std::max(l.w, l.h) <= min_leaf) continue;
                bool d = false;
                for (int x = l.x; x < l.x + l.w && !d; ++x)
                    d = (l.row > 0 && differs(i, owner[static_cast<size_t>(l.row - 1) * W + x])) ||
                        (l.row + l.h < H && differs(i, owner[static_cast<size_t>(l.row + l.h) * W + x]));
                for (int r = l.row; r < l.row + l.h && !d; ++r)
                    d = (l.x > 0 && differs(i, owner[static_cast<size_t>(r) * W + l.x - 1])) ||
                        (l.x + l.w < W && differs(i, owner[static_cast<size_t>(r) * W + l.x + l.w]));
                split[i] = d;
            }
            std::vector<rt::Leaf> next;
            std::vector<rt::Sample> fresh;
            next.reserve(leaves.size());
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                if (!split[i]) {
                    next.push_back(l);
                    continue;
                }
                const int hw = (l.w + 1) / 2, hh = (l.h + 1) / 2;
                for (int q = 0; q < 4; ++q) {
                    rt::Leaf c{l.x + (q & 1 ? hw : 0), l.row + (q & 2 ? hh : 0), q & 1 ? l.w - hw : hw,
                               q & 2 ? l.h - hh : hh};
                    if (c.w <= 0 || c.h <= 0) continue;
                    next.push_back(c);
                    rt::Sample s = rt::leaf_sample(c, H, pj, frame_seed);
                    uint8_t& m = plan.sampled[static_cast<size_t>(s.row) * W + s.x];
                    if (!m) fresh.push_back(s), m = 1; // a pixel already traced keeps its value
                }
            }
            if (fresh.empty() && next.size() == leaves.size()) break;
            leaves = std::move(next);
            ++plan.refine_passes;
            std::sort(fresh.begin(), fresh.end(), [](const rt::Sample& a, const rt::Sample& b) {
                return a.row != b.row ? a.row < b.row : a.x < b.x;
            });
            trace_all(frame, fresh, W, H, threads, hook, rgb);
            plan.refined_samples += fresh.size();
        }
        // The refined plan: its leaves and every sampled pixel, in units as make_plan puts them.
        plan.leaves = std::move(leaves);
        std::vector<rt::Sample> all;
        for (int r = 0; r < H; ++r)
            for (int x = 0; x < W; ++x)
                if (plan.sampled[static_cast<size_t>(r) * W + x])
                    all.push_back(rt::pixel_sample(x, r, H, pj, frame_seed));
        distribute(plan, std::move(all));
    }
    plan.traced_rgb = std::move(rgb);
}

std::vector<float> quadtree_picture(const Plan& plan) {
    const int W = plan.width, H = plan.height;
    std::vector<float> img(static_cast<size_t>(W) * H, 0.0f);
    auto set = [&](int x, int r) {
        if (x >= 0 && x < W && r >= 0 && r < H) img[static_cast<size_t>(r) * W + x] = 1.0f;
    };
    // A rectangle's outline, closed ranges of columns and rows.
    auto outline = [&](int x0, int r0, int x1, int r1) {
        for (int x = x0; x <= x1; ++x) set(x, r0), set(x, r1);
        for (int r = r0; r <= r1; ++r) set(x0, r), set(x1, r);
    };
    if (plan.mode == Mode::Quadtree) {
        // Each leaf draws its top and left sides; the picture's right and bottom close the grid.
        for (const auto& l : plan.leaves) {
            for (int x = l.x; x < l.x + l.w; ++x) set(x, l.row);
            for (int r = l.row; r < l.row + l.h; ++r) set(l.x, r);
        }
        outline(0, 0, W - 1, H - 1);
    } else if (plan.interpolated()) {
        for (const auto& c : plan.adaptive.cells) outline(c.xa, c.ra, c.xb, c.rb);
        for (size_t i = 0; i < img.size(); ++i)
            if (plan.adaptive.traced[i]) img[i] = 1.0f;
    } else {
        std::fill(img.begin(), img.end(), 1.0f);
    }
    return img;
}

std::vector<float> samples_picture(const Plan& plan) {
    std::vector<float> img(plan.sampled.size());
    for (size_t i = 0; i < img.size(); ++i) img[i] = plan.sampled[i] ? 1.0f : 0.0f;
    return img;
}

} // namespace qsr
