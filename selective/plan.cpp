// plan.cpp: the selective modes' plans over a guide, in row units (see plan.h).
#include "selective/plan.h"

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

// The full mode's units are -ps 1's bands, so that it traces what -ps 1 traces in the same chunks
// and gives the same picture, the cache's values included.
constexpr int kFullUnitRows = 4;

void even_units(Plan& p, int rows) {
    for (int r = 0; r < p.height; r += rows) p.unit_row.push_back(r);
    p.unit_row.push_back(p.height);
}

} // namespace

size_t unit_of(const Plan& p, int row) {
    auto it = std::upper_bound(p.unit_row.begin(), p.unit_row.end(), row);
    return static_cast<size_t>(it - p.unit_row.begin()) - 1;
}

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

bool tile_traces(Mode mode, const rt::TileRect& t, const rt::Sample& s) {
    if (t.empty()) return true;
    const int m = mode == Mode::Adaptive ? 4 : 0; // the adaptive plan's step (adaptive_plan.cpp)
    return s.x >= t.x0 - m && s.x < t.x1 + m && s.row >= t.y0 - m && s.row < t.y1 + m;
}

void crop_plan(Plan& p, const rt::TileRect& t) {
    auto inside = [&](const rt::Sample& s) { return tile_traces(p.mode, t, s); };
    p.samples = p.first_samples = 0;
    for (size_t u = 0; u < p.unit_samples.size(); ++u) {
        std::vector<rt::Sample>& ss = p.unit_samples[u];
        const bool marks = u < p.unit_first.size() && !p.unit_first[u].empty();
        size_t k = 0;
        for (size_t i = 0; i < ss.size(); ++i) {
            if (!inside(ss[i])) {
                p.sampled[static_cast<size_t>(ss[i].row) * p.width + ss[i].x] = 0;
                continue;
            }
            if (marks) {
                p.unit_first[u][k] = p.unit_first[u][i];
                p.first_samples += p.unit_first[u][k];
            }
            ss[k++] = ss[i];
        }
        ss.resize(k);
        if (marks) p.unit_first[u].resize(k);
        p.samples += k;
    }
}

} // namespace qsr
