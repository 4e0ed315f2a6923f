// refine_bands.cpp: -Ed's refinement as sweeps over bands, the state in temporary files (see
// refine_bands.h).
#include "selective/refine_bands.h"

#include "rtrace_core/error.h"
#include "selective/plan_picture_rows.h"

#include <algorithm>
#include <map>
#include <mutex>

namespace qsr {

namespace {

// A sampled pixel and its traced value, as stored.
struct Px {
    int32_t x, row;
    float rgb[3];
};

// A band's record in the state file: its leaves, then its sampled pixels (by row, then column).
struct BlockHead {
    uint64_t leaves, samples;
};

int chunks_across(int width) { return (width + rt::kChunkWidth - 1) / rt::kChunkWidth; }

bool by_pixel(const rt::Sample& a, const rt::Sample& b) { return a.row != b.row ? a.row < b.row : a.x < b.x; }

} // namespace

// One band in memory: its leaves and samples and, for a sweep, each pixel's value (set where
// sampled only: a leaf's sample pixel always is), whether it is sampled, the leaf that covers
// it, and each leaf's sample pixel.
struct RefinedBands::Block {
    int r0 = 0, r1 = 0;
    std::vector<rt::Leaf> leaves;
    std::vector<Px> samples;
    std::unique_ptr<float[]> rgb;
    std::vector<uint8_t> sampled;
    std::vector<int32_t> owner;
    std::vector<size_t> at;
    bool empty() const { return r1 <= r0; }
};

// Where the next band's records start in the state, fresh-sample and value files.
struct RefinedBands::Reader {
    uint64_t state = 0, fresh = 0, values = 0;
};

RefinedBands::RefinedBands(const rt::FrameRenderer& frame, UnitSource& units, rt::GuideRows& guide,
                           const SelectiveOptions& o, double pj, uint64_t frame_seed, int threads, SampleHook* hook)
    : guide_(guide), o_(o), pj_(pj), seed_(frame_seed), width_(guide.width()), height_(guide.height()) {
    if (o.mode != Mode::Quadtree) throw rt::Error(rt::ErrorKind::Internal, "bands refined for a quadtree only");
    if (!frame.region().empty()) throw rt::Error(rt::ErrorKind::Internal, "-Ed's refinement of a tile");
    // Both powers of two: a band holds whole tiles (whose leaves never leave them) and whole waves.
    block_rows_ = std::max(o.qt.max_leaf, kUnitRows);
    blocks_ = (height_ + block_rows_ - 1) / block_rows_;
    trace_plan(frame, units, threads, hook);
    if (o.refine <= 0) return;
    while (sweep()) {
        ++passes_;
        trace_fresh(frame, threads, hook);
    }
}

RefinedBands::~RefinedBands() = default;

void RefinedBands::trace_plan(const rt::FrameRenderer& frame, UnitSource& units, int threads, SampleHook* hook) {
    // The plan as it is, anchors first: exactly what render_units traces; each band's sampled
    // pixels go to the state file as its last row comes out.
    state_ = std::make_unique<rt::SpillFile>("refinement's samples");
    std::vector<Px> band;
    int band_end = std::min(height_, block_rows_);
    render_units(frame, units, threads, 0, [&](int r, const float* rgb, const uint8_t* sampled) {
        for (int x = 0; x < width_; ++x)
            if (sampled[x]) band.push_back(Px{x, r, {rgb[3 * x], rgb[3 * x + 1], rgb[3 * x + 2]}});
        if (r + 1 < band_end) return;
        const BlockHead h{0, band.size()};
        state_->append(&h, sizeof h);
        state_->append(band.data(), band.size() * sizeof(Px));
        samples_ += band.size();
        band.clear();
        band_end = std::min(height_, band_end + block_rows_);
    }, nullptr, nullptr, hook);
    leaves_from_guide_ = true;
}

RefinedBands::Block RefinedBands::read_block(Reader& rd, int b, bool leaves) const {
    Block blk;
    blk.r0 = b * block_rows_, blk.r1 = std::min(height_, blk.r0 + block_rows_);
    BlockHead h{};
    state_->read(rd.state, &h, sizeof h);
    rd.state += sizeof h;
    if (leaves && leaves_from_guide_) {
        blk.leaves = rt::quadtree_leaves(guide_.band(blk.r0, blk.r1), blk.r0, height_, o_.qt);
    } else if (leaves) {
        blk.leaves.resize(h.leaves);
        state_->read(rd.state, blk.leaves.data(), h.leaves * sizeof(rt::Leaf));
    }
    rd.state += h.leaves * sizeof(rt::Leaf);
    blk.samples.resize(h.samples);
    state_->read(rd.state, blk.samples.data(), h.samples * sizeof(Px));
    rd.state += h.samples * sizeof(Px);
    if (!fresh_) return blk;
    // The samples the last pass added, wave by wave, with the values it traced: merged in.
    std::vector<Px> added;
    for (int w = blk.r0 / kUnitRows; w * kUnitRows < blk.r1; ++w) {
        uint32_t n = 0;
        fresh_->read(rd.fresh, &n, sizeof n);
        rd.fresh += sizeof n;
        std::vector<rt::Sample> ss(n);
        fresh_->read(rd.fresh, ss.data(), n * sizeof(rt::Sample));
        rd.fresh += n * sizeof(rt::Sample);
        std::vector<float> v(3 * static_cast<size_t>(n));
        values_->read(rd.values, v.data(), v.size() * sizeof(float));
        rd.values += v.size() * sizeof(float);
        for (uint32_t i = 0; i < n; ++i) added.push_back(Px{ss[i].x, ss[i].row, {v[3 * i], v[3 * i + 1], v[3 * i + 2]}});
    }
    if (!added.empty()) {
        std::vector<Px> all(blk.samples.size() + added.size());
        std::merge(blk.samples.begin(), blk.samples.end(), added.begin(), added.end(), all.begin(),
                   [](const Px& a, const Px& c) { return a.row != c.row ? a.row < c.row : a.x < c.x; });
        blk.samples = std::move(all);
    }
    return blk;
}

void RefinedBands::prepare(Block& blk) const {
    const size_t W = static_cast<size_t>(width_), n = static_cast<size_t>(blk.r1 - blk.r0) * W;
    blk.rgb.reset(new float[3 * n]); // not cleared: read at sampled pixels only
    blk.sampled.assign(n, 0);
    for (const Px& p : blk.samples) {
        const size_t i = static_cast<size_t>(p.row - blk.r0) * W + p.x;
        std::copy(p.rgb, p.rgb + 3, blk.rgb.get() + 3 * i);
        blk.sampled[i] = 1;
    }
    blk.owner.assign(n, 0);
    blk.at.resize(blk.leaves.size());
    for (size_t i = 0; i < blk.leaves.size(); ++i) {
        const rt::Leaf& l = blk.leaves[i];
        const rt::Sample s = rt::leaf_sample(l, height_, pj_, seed_);
        blk.at[i] = static_cast<size_t>(s.row - blk.r0) * W + s.x;
        for (int r = l.row; r < l.row + l.h; ++r)
            std::fill(&blk.owner[static_cast<size_t>(r - blk.r0) * W + l.x],
                      &blk.owner[static_cast<size_t>(r - blk.r0) * W + l.x + l.w], static_cast<int32_t>(i));
    }
}

bool RefinedBands::sweep() {
    const int W = width_, H = height_, min_leaf = o_.qt.min_leaf;
    const double contrast = o_.refine;
    auto state = std::make_unique<rt::SpillFile>("refinement's leaves and samples");
    auto fresh = std::make_unique<rt::SpillFile>("refinement's new samples");
    Reader rd;
    Block prev, cur = read_block(rd, 0, true), next;
    prepare(cur);
    if (blocks_ > 1) next = read_block(rd, 1, true), prepare(next);
    bool changed = false;
    uint64_t added = 0;
    for (int b = 0; b < blocks_; ++b) {
        most_held_ = std::max<size_t>(most_held_, !prev.empty() + !cur.empty() + !next.empty());
        // The leaf covering pixel (x, r), r in this band or the rows beside it, and its sample's value.
        auto differs = [&](size_t i, int x, int r) {
            const Block& blk = r < cur.r0 ? prev : r >= cur.r1 ? next : cur;
            const size_t j = static_cast<size_t>(blk.owner[static_cast<size_t>(r - blk.r0) * W + x]);
            if (&blk == &cur && j == i) return false;
            return rt::bigdiff(cur.rgb.get() + 3 * cur.at[i], blk.rgb.get() + 3 * blk.at[j], contrast);
        };
        std::vector<rt::Leaf> leaves;
        std::vector<rt::Sample> added_here;
        leaves.reserve(cur.leaves.size());
        for (size_t i = 0; i < cur.leaves.size(); ++i) {
            const rt::Leaf& l = cur.leaves[i];
            bool d = false;
            if (std::max(l.w, l.h) > min_leaf) {
                for (int x = l.x; x < l.x + l.w && !d; ++x)
                    d = (l.row > 0 && differs(i, x, l.row - 1)) || (l.row + l.h < H && differs(i, x, l.row + l.h));
                for (int r = l.row; r < l.row + l.h && !d; ++r)
                    d = (l.x > 0 && differs(i, l.x - 1, r)) || (l.x + l.w < W && differs(i, l.x + l.w, r));
            }
            if (!d) {
                leaves.push_back(l);
                continue;
            }
            changed = true;
            const int hw = (l.w + 1) / 2, hh = (l.h + 1) / 2;
            for (int q = 0; q < 4; ++q) {
                const rt::Leaf c{l.x + (q & 1 ? hw : 0), l.row + (q & 2 ? hh : 0), q & 1 ? l.w - hw : hw,
                                 q & 2 ? l.h - hh : hh};
                if (c.w <= 0 || c.h <= 0) continue;
                leaves.push_back(c);
                const rt::Sample s = rt::leaf_sample(c, H, pj_, seed_);
                uint8_t& m = cur.sampled[static_cast<size_t>(s.row - cur.r0) * W + s.x];
                if (!m) added_here.push_back(s), m = 1; // a pixel already traced keeps its value
            }
        }
        std::sort(added_here.begin(), added_here.end(), by_pixel);
        added += added_here.size();
        const BlockHead h{leaves.size(), cur.samples.size()};
        state->append(&h, sizeof h);
        state->append(leaves.data(), leaves.size() * sizeof(rt::Leaf));
        state->append(cur.samples.data(), cur.samples.size() * sizeof(Px));
        // The new samples by wave of kUnitRows rows, as trace_fresh hands them out.
        size_t k = 0;
        for (int w = cur.r0 / kUnitRows; w * kUnitRows < cur.r1; ++w) {
            const size_t k0 = k;
            while (k < added_here.size() && added_here[k].row < (w + 1) * kUnitRows) ++k;
            const uint32_t n = static_cast<uint32_t>(k - k0);
            fresh->append(&n, sizeof n);
            fresh->append(added_here.data() + k0, n * sizeof(rt::Sample));
        }
        prev = std::move(cur);
        cur = std::move(next);
        next = Block();
        if (b + 2 < blocks_) next = read_block(rd, b + 2, true), prepare(next);
    }
    state_ = std::move(state);
    leaves_from_guide_ = false;
    if (!changed) { // nothing split: the samples as they are, all merged into the state
        fresh_.reset();
        values_.reset();
        return false;
    }
    fresh_ = std::move(fresh);
    refined_ += added;
    samples_ += added;
    return true;
}

void RefinedBands::trace_fresh(const rt::FrameRenderer& frame, int threads, SampleHook* hook) {
    // trace_samples' chunks and waves, a wave's samples read as it is first asked for and its
    // values written once it is done (waves finish in order).
    const int waves = (height_ + kUnitRows - 1) / kUnitRows, per_wave = chunks_across(width_);
    struct Wave {
        std::vector<rt::Sample> samples;
        std::vector<float> rgb;
    };
    std::map<int, std::unique_ptr<Wave>> flight;
    std::mutex mu;
    int loaded = 0;
    uint64_t at = 0;
    auto wave = [&](int w) -> Wave& {
        std::lock_guard<std::mutex> lk(mu);
        for (; loaded <= w; ++loaded) {
            auto wv = std::make_unique<Wave>();
            uint32_t n = 0;
            fresh_->read(at, &n, sizeof n);
            at += sizeof n;
            wv->samples.resize(n);
            fresh_->read(at, wv->samples.data(), n * sizeof(rt::Sample));
            at += n * sizeof(rt::Sample);
            wv->rgb.assign(3 * static_cast<size_t>(n), 0.0f);
            flight[loaded] = std::move(wv);
        }
        return *flight.at(w); // a map's nodes stay put while others come and go
    };
    auto values = std::make_unique<rt::SpillFile>("refinement's traced values");
    frame.run_chunks(waves, per_wave, threads,
                     [&](int w, int k) {
                         Wave& wv = wave(w);
                         for (size_t i = 0; i < wv.samples.size(); ++i) {
                             const rt::Sample& s = wv.samples[i];
                             if (s.x / rt::kChunkWidth != k) continue;
                             if (hook) hook->begin(s, false);
                             const rt::Color c = frame.trace_point(s.px, s.py, s.seed);
                             if (hook) hook->end();
                             wv.rgb[3 * i] = static_cast<float>(c.r);
                             wv.rgb[3 * i + 1] = static_cast<float>(c.g);
                             wv.rgb[3 * i + 2] = static_cast<float>(c.b);
                         }
                     },
                     [&](int w) {
                         wave(w); // (a wave with no chunk traced yet: none, or all empty)
                         std::lock_guard<std::mutex> lk(mu);
                         auto it = flight.find(w);
                         values->append(it->second->rgb.data(), it->second->rgb.size() * sizeof(float));
                         flight.erase(it);
                     },
                     nullptr);
    values_ = std::move(values);
}

void RefinedBands::emit(int first_row, const Emit& emit, const std::atomic<bool>* stop,
                        PlanProgress* progress) const {
    const size_t W = static_cast<size_t>(width_);
    std::vector<float> rgb(3 * W);
    std::vector<uint8_t> sampled(W);
    Reader rd;
    for (int b = 0; b < blocks_; ++b) {
        const Block blk = read_block(rd, b, false);
        size_t k = 0;
        for (int r = blk.r0; r < blk.r1; ++r) {
            std::fill(rgb.begin(), rgb.end(), 0.0f);
            std::fill(sampled.begin(), sampled.end(), 0);
            for (; k < blk.samples.size() && blk.samples[k].row == r; ++k) {
                const Px& p = blk.samples[k];
                std::copy(p.rgb, p.rgb + 3, &rgb[3 * static_cast<size_t>(p.x)]);
                sampled[static_cast<size_t>(p.x)] = 1;
            }
            if (r < first_row) continue;
            if (stop && stop->load()) return;
            emit(r, rgb.data(), sampled.data());
            if (progress) progress->rows_done.fetch_add(1);
        }
    }
}

void RefinedBands::draw(PlanPictureRows& pictures) const {
    Reader rd;
    for (int b = 0; b < blocks_; ++b) {
        const Block blk = read_block(rd, b, true);
        for (const rt::Leaf& l : blk.leaves) pictures.leaf(l);
        for (const Px& p : blk.samples) pictures.traced(p.x, p.row);
        pictures.written_below(blk.r1);
    }
    pictures.commit();
}

} // namespace qsr
