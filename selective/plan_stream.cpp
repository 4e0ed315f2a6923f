// plan_stream.cpp: a plan's work units, made from the guide's bands as they are asked for, or
// taken from a plan made whole (see plan_stream.h).
#include "selective/plan_stream.h"

#include "rtrace_core/error.h"
#include "selective/plan_picture_rows.h"

#include <algorithm>

namespace qsr {

void fill_unit_row(const PlanUnit& u, int width, int row, const std::function<const float*(int)>& row_at,
                   float* out) {
    const size_t base = static_cast<size_t>(row - u.row0) * width;
    for (int x = 0; x < width; ++x) {
        const int32_t k = u.owner[base + x];
        if (k < 0) continue;
        const rt::GridCell& c = u.cells[static_cast<size_t>(k)];
        rt::AdaptivePlan::interpolate(c, x, row, row_at(c.ra), row_at(c.rb), &out[3 * x]);
    }
}

size_t UnitSource::unit_of(int row) const {
    size_t lo = 0, hi = units(); // the last unit whose first row is at or above `row`
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        (unit_row(mid) <= row ? lo : hi) = mid;
    }
    return lo;
}

// ---------------------------------------------------------------------------------------------
// A plan made whole

void WholeUnits::begin_pass(size_t) {
    std::lock_guard<std::mutex> lk(mu_);
    made_.clear();
}

const PlanUnit& WholeUnits::unit(size_t u) {
    std::lock_guard<std::mutex> lk(mu_);
    std::unique_ptr<PlanUnit>& slot = made_[u];
    if (slot) return *slot;
    slot = std::make_unique<PlanUnit>();
    PlanUnit& pu = *slot;
    const Plan& p = plan_;
    const size_t W = static_cast<size_t>(p.width);
    pu.row0 = p.unit_row[u], pu.row1 = p.unit_row[u + 1];
    pu.samples = p.unit_samples[u];
    if (u < p.unit_first.size()) pu.first = p.unit_first[u];
    const size_t a = static_cast<size_t>(pu.row0) * W, b = static_cast<size_t>(pu.row1) * W;
    if (p.sparse()) pu.sampled.assign(p.sampled.begin() + static_cast<std::ptrdiff_t>(a), p.sampled.begin() + static_cast<std::ptrdiff_t>(b));
    if (p.interpolated()) {
        pu.owner.assign(b - a, -1);
        std::map<int32_t, int32_t> local;
        for (size_t i = a; i < b; ++i) {
            const int32_t k = p.adaptive.owner[i];
            if (k < 0) continue;
            auto [it, fresh] = local.emplace(k, static_cast<int32_t>(pu.cells.size()));
            if (fresh) pu.cells.push_back(p.adaptive.cells[static_cast<size_t>(k)]);
            pu.owner[i - a] = it->second;
        }
    }
    return pu;
}

void WholeUnits::release_below(size_t u) {
    std::lock_guard<std::mutex> lk(mu_);
    made_.erase(made_.begin(), made_.lower_bound(u));
}

// ---------------------------------------------------------------------------------------------
// A plan made as it is traced

namespace {

// The grid rows of srpict's 4x4 plan (adaptive_plan): every 4th row and the last.
constexpr int kStep = 4;

} // namespace

PlanStream::PlanStream(rt::GuideRows& guide, const SelectiveOptions& o, double pj, uint64_t frame_seed,
                       const rt::TileRect& region, PlanPictureRows* pictures)
    : guide_(guide), o_(o), pj_(pj), seed_(frame_seed), region_(region), pictures_(pictures) {
    const int H = guide.height();
    plan_.mode = o.mode;
    plan_.width = guide.width(), plan_.height = H;
    plan_.streamed = true;
    switch (o.mode) {
    case Mode::Quadtree:
        if (std::string err = rt::check(o.qt); !err.empty()) throw rt::Error(rt::ErrorKind::User, err);
        units_ = static_cast<size_t>((H + kUnitRows - 1) / kUnitRows);
        block_rows_ = std::max(o.qt.max_leaf, kUnitRows); // both powers of two: whole units and tiles
        break;
    case Mode::Adaptive: {
        const size_t grid = static_cast<size_t>((H + kStep - 1) / kStep) + ((H - 1) % kStep != 0 ? 1 : 0);
        units_ = grid > 1 ? grid - 1 : 1; // a unit per band of blocks, the last row with the last
        break;
    }
    case Mode::Full: units_ = static_cast<size_t>((H + 3) / 4); break; // -ps 1's bands (plan.cpp)
    case Mode::Corners: throw rt::Error(rt::ErrorKind::Internal, "the corners mode plans as it traces");
    }
    // Every unit once, for the count; every row of the guide read, for its errors and non-finite
    // pixels, also outside a tile.
    counting_ = true;
    begin_pass(0);
    for (size_t u = 0; u < units_; ++u) {
        counted_ += unit(u).samples.size();
        release_below(u + 1);
    }
    counting_ = false;
    if (pictures_) pictures_->commit();
    pictures_ = nullptr;
    plan_.samples = counted_;
}

int PlanStream::unit_row(size_t u) const {
    const int H = plan_.height;
    if (u >= units_) return H;
    switch (plan_.mode) {
    case Mode::Quadtree: return static_cast<int>(u) * kUnitRows;
    case Mode::Full: return static_cast<int>(u) * 4;
    default: return static_cast<int>(u) * kStep;
    }
}

void PlanStream::set_anchors(int spacing) {
    anchors_ = plan_.mode == Mode::Quadtree ? std::max(0, spacing) : 0;
}

bool PlanStream::inside(const rt::Sample& s) const { return tile_traces(plan_.mode, region_, s); }

PlanStream::Slot& PlanStream::slot(size_t u) {
    std::unique_ptr<Slot>& s = slots_[u];
    if (!s) {
        s = std::make_unique<Slot>();
        s->unit.row0 = unit_row(u), s->unit.row1 = unit_row(u + 1);
        most_held_ = std::max(most_held_, slots_.size());
    }
    return *s;
}

void PlanStream::begin_pass(size_t first) {
    std::lock_guard<std::mutex> lk(mu_);
    slots_.clear();
    bands_.clear();
    next_unit_ = first;
    if (plan_.mode == Mode::Quadtree) {
        // From the block that holds the first unit's rows, and the band of anchors they lie in.
        int start = unit_row(first);
        if (anchors_ > 0) {
            next_anchor_row_ = start / anchors_;
            start = next_anchor_row_ * anchors_;
        }
        next_block_ = start / block_rows_;
        planned_rows_ = next_block_ * block_rows_;
    }
}

const PlanUnit& PlanStream::unit(size_t u) {
    std::lock_guard<std::mutex> lk(mu_);
    make_until(u);
    auto it = slots_.find(u);
    if (it == slots_.end() || !it->second->ready) throw rt::Error(rt::ErrorKind::Internal, "a plan unit asked for out of turn");
    return it->second->unit;
}

void PlanStream::release_below(size_t u) {
    std::lock_guard<std::mutex> lk(mu_);
    slots_.erase(slots_.begin(), slots_.lower_bound(u));
}

void PlanStream::make_until(size_t u) {
    if (u >= units_) throw rt::Error(rt::ErrorKind::Internal, "a plan unit past the picture");
    if (plan_.mode == Mode::Quadtree) {
        while (true) {
            auto it = slots_.find(u);
            if (it != slots_.end() && it->second->ready) return;
            if (planned_rows_ >= plan_.height) return; // (an error for unit())
            plan_block();
        }
    }
    for (; next_unit_ <= u; ++next_unit_) {
        if (plan_.mode == Mode::Adaptive)
            make_adaptive_unit(next_unit_);
        else
            make_full_unit(next_unit_);
    }
}

void PlanStream::finish_unit(Slot& s) {
    PlanUnit& pu = s.unit;
    if (plan_.sparse()) {
        const size_t W = static_cast<size_t>(plan_.width);
        pu.sampled.assign(static_cast<size_t>(pu.row1 - pu.row0) * W, 0);
        for (const rt::Sample& smp : pu.samples) pu.sampled[static_cast<size_t>(smp.row - pu.row0) * W + smp.x] = 1;
    }
    s.ready = true;
}

void PlanStream::plan_block() {
    const int H = plan_.height;
    const int r0 = next_block_ * block_rows_, r1 = std::min(H, r0 + block_rows_);
    ++next_block_;
    const size_t u0 = static_cast<size_t>(r0 / kUnitRows), u1 = static_cast<size_t>((r1 - 1) / kUnitRows) + 1;
    for (size_t u = u0; u < u1; ++u) slot(u);
    // A tile's samples lie in its rows: the tiles of other rows are not planned.
    const bool wanted = region_.empty() || (r0 < region_.y1 && r1 > region_.y0);
    if (wanted || counting_) {
        const rt::Guide band = guide_.band(r0, r1);
        const std::vector<rt::Leaf> leaves = wanted ? rt::quadtree_leaves(band, r0, H, o_.qt) : std::vector<rt::Leaf>();
        if (count_only()) {
            counted_ += leaves.size(); // a sample a leaf
        } else {
            for (const rt::Leaf& leaf : leaves) {
                const rt::Sample s = rt::leaf_sample(leaf, H, pj_, seed_);
                if (pictures_) pictures_->leaf(leaf), pictures_->traced(s.x, s.row);
                if (!inside(s)) continue;
                Slot& sl = slot(static_cast<size_t>(s.row / kUnitRows));
                sl.unit.samples.push_back(s);
                sl.leaf.push_back(std::max(leaf.w, leaf.h));
            }
        }
    }
    // Each unit by pixel, as distribute() sorts it. The leaves come tile by tile, each in Z
    // order, so the samples of one row come left to right (two leaves that share rows lie side
    // by side, the left one first): ordering them by row alone, keeping their order within a
    // row, is the sort.
    for (size_t u = u0; u < u1; ++u) {
        Slot& sl = slot(u);
        const auto& ss = sl.unit.samples;
        const int row0 = sl.unit.row0, rows = sl.unit.row1 - row0;
        std::vector<size_t> start(static_cast<size_t>(rows) + 1, 0);
        for (const rt::Sample& smp : ss) ++start[static_cast<size_t>(smp.row - row0) + 1];
        for (int r = 0; r < rows; ++r) start[static_cast<size_t>(r) + 1] += start[static_cast<size_t>(r)];
        std::vector<rt::Sample> samples(ss.size());
        std::vector<int> leaf(ss.size());
        for (size_t i = 0; i < ss.size(); ++i) {
            const size_t k = start[static_cast<size_t>(ss[i].row - row0)]++;
            samples[k] = ss[i], leaf[k] = sl.leaf[i];
        }
        sl.unit.samples = std::move(samples);
        sl.leaf = std::move(leaf);
    }
    planned_rows_ = r1;
    if (pictures_) pictures_->written_below(r1);
    if (anchors_ > 0)
        while (next_anchor_row_ * anchors_ < H && std::min(H, (next_anchor_row_ + 1) * anchors_) <= planned_rows_)
            choose_band_anchors(next_anchor_row_++);
    const int decided = anchors_ > 0 ? std::min(H, next_anchor_row_ * anchors_) : H;
    for (auto& [u, sl] : slots_)
        if (!sl->ready && sl->unit.row1 <= planned_rows_ && sl->unit.row1 <= decided) finish_unit(*sl);
}

void PlanStream::choose_band_anchors(int cy) {
    // choose_anchors() within one band of -Ea rows: in each cell, the sample of the largest leaf,
    // the first in plan order (unit by unit, each by pixel) among equals.
    const int s = anchors_, H = plan_.height;
    const int ra = cy * s, rb = std::min(H, ra + s);
    const size_t cw = static_cast<size_t>((plan_.width + s - 1) / s);
    std::vector<int> best(cw, 0);
    std::vector<std::pair<Slot*, size_t>> pick(cw, {nullptr, 0});
    for (size_t u = static_cast<size_t>(ra / kUnitRows); u <= static_cast<size_t>((rb - 1) / kUnitRows); ++u) {
        auto it = slots_.find(u);
        if (it == slots_.end()) throw rt::Error(rt::ErrorKind::Internal, "anchors chosen in a unit not planned");
        Slot& sl = *it->second;
        if (sl.unit.first.size() != sl.unit.samples.size()) sl.unit.first.assign(sl.unit.samples.size(), 0);
        for (size_t i = 0; i < sl.unit.samples.size(); ++i) {
            const rt::Sample& smp = sl.unit.samples[i];
            if (smp.row < ra || smp.row >= rb) continue;
            const size_t c = static_cast<size_t>(smp.x / s);
            if (sl.leaf[i] > best[c]) best[c] = sl.leaf[i], pick[c] = {&sl, i};
        }
    }
    for (const auto& [sl, i] : pick)
        if (sl) sl->unit.first[i] = 1;
}

int PlanStream::grid_row(size_t k) const {
    return std::min(static_cast<int>(k) * kStep, plan_.height - 1);
}

const rt::AdaptivePlan& PlanStream::band(size_t k) {
    std::unique_ptr<rt::AdaptivePlan>& b = bands_[k];
    if (!b) {
        // The blocks between grid rows k and k+1, corner rows included: the whole plan's blocks
        // there, its grid of columns and its recursion being the same.
        const rt::Guide g = guide_.band(grid_row(k), grid_row(k + 1) + 1);
        b = std::make_unique<rt::AdaptivePlan>(rt::adaptive_plan(g, o_.qt.threshold, kStep));
    }
    return *b;
}

void PlanStream::make_adaptive_unit(size_t u) {
    const int W = plan_.width, H = plan_.height;
    Slot& sl = slot(u);
    PlanUnit& pu = sl.unit;
    const rt::AdaptivePlan* prev = u > 0 ? &band(u - 1) : nullptr;
    const rt::AdaptivePlan& cur = band(u);
    const int g = grid_row(u), gp = u > 0 ? grid_row(u - 1) : 0;
    // Cells in the picture's rows, each once, as the unit's pixels name them.
    std::vector<int32_t> prev_local(prev ? prev->cells.size() : 0, -1), cur_local(cur.cells.size(), -1);
    auto cell = [&](bool above, int32_t k) {
        int32_t& at = (above ? prev_local : cur_local)[static_cast<size_t>(k)];
        if (at < 0) {
            rt::GridCell c = (above ? prev->cells : cur.cells)[static_cast<size_t>(k)];
            const int off = above ? gp : g;
            c.ra += off, c.rb += off;
            at = static_cast<int32_t>(pu.cells.size());
            pu.cells.push_back(c);
        }
        return at;
    };
    // Counting the whole picture's samples, the traced pixels are all there is to know.
    const bool count_only = this->count_only();
    if (pictures_) // this band's blocks, drawn once (their bottom row is the next unit's first)
        for (rt::GridCell c : cur.cells) {
            c.ra += g, c.rb += g;
            pictures_->cell(c);
        }
    if (!count_only) pu.owner.assign(static_cast<size_t>(pu.row1 - pu.row0) * W, -1);
    for (int r = pu.row0; r < pu.row1; ++r)
        for (int x = 0; x < W; ++x) {
            const size_t i = static_cast<size_t>(r - g) * W + x;
            bool traced = cur.traced[i] != 0;
            int32_t own = -1;
            if (r == g && prev) {
                // The grid row the band above shares: traced by either band, and else filled by
                // the band above's cell, the first in plan order to hold it.
                const size_t j = static_cast<size_t>(g - gp) * W + x;
                traced = traced || prev->traced[j];
                if (count_only) {
                    counted_ += traced;
                    continue;
                }
                if (!traced) own = prev->owner[j] >= 0 ? cell(true, prev->owner[j]) : cur.owner[i] >= 0 ? cell(false, cur.owner[i]) : -1;
            } else if (count_only) {
                counted_ += traced;
                continue;
            } else if (!traced && cur.owner[i] >= 0) {
                own = cell(false, cur.owner[i]);
            }
            if (traced) {
                const rt::Sample s = rt::pixel_sample(x, r, H, pj_, seed_);
                if (inside(s)) pu.samples.push_back(s);
                if (pictures_) pictures_->traced(x, r);
            } else {
                pu.owner[static_cast<size_t>(r - pu.row0) * W + x] = own;
            }
        }
    bands_.erase(bands_.begin(), bands_.lower_bound(u)); // the next unit needs this band alone
    if (pictures_) pictures_->written_below(pu.row1);
    finish_unit(sl);
}

void PlanStream::make_full_unit(size_t u) {
    const int W = plan_.width, H = plan_.height;
    Slot& sl = slot(u);
    PlanUnit& pu = sl.unit;
    if (pictures_) pictures_->written_below(pu.row1); // every pixel traced
    if (counting_) {
        guide_.band(pu.row0, pu.row1); // read, for its errors and non-finite pixels
        if (region_.empty()) {
            counted_ += static_cast<uint64_t>(pu.row1 - pu.row0) * W;
            finish_unit(sl);
            return;
        }
    }
    for (int r = pu.row0; r < pu.row1; ++r)
        for (int x = 0; x < W; ++x) {
            const rt::Sample s = rt::pixel_sample(x, r, H, pj_, seed_);
            if (inside(s)) pu.samples.push_back(s);
        }
    finish_unit(sl);
}

} // namespace qsr
