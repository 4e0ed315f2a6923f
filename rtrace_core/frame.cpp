// frame.cpp: pixels, rpict's adaptive sampling (-ps spacing, -pt threshold: bisect where samples
// differ, interpolate where they agree), the chunks that threads share deterministically, and
// in-order scanline output.
#include "rtrace_core/frame.h"

#include "rtrace_core/ambient.h"
#include "rtrace_core/predict_split.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <initializer_list>
#include <map>
#include <mutex>
#include <thread>

namespace rt {

FrameRenderer::FrameRenderer(const Renderer& ren, const View& view, const FrameOptions& fo)
    : ren_(ren), view_(view), fo_(fo),
      small_sources_(ren, view, fo.xres, fo.yres, fo.seed,
                     fo.spacing_at ? fo.spacing_at
                                   : std::function<int(int, int, int, int)>(
                                         [ps = std::max(1, fo.ps)](int, int, int, int) { return ps; })) {}

Color FrameRenderer::trace_point(double px, double py, uint64_t seed) const {
    Rng rng(seed);
    Vec3 org, dir;
    double tmax = view_.ray(px / fo_.xres, py / fo_.yres, org, dir);
    if (tmax < -kFtiny) return Color();
    Ray r = ren_.primary(org, dir, tmax, &rng);
    ren_.stats().primary_rays.add();
    ren_.trace(r);
    if (!ren_.stats().primary_hit.load(std::memory_order_relaxed) && (r.t < kHuge || !r.col.is_black()))
        ren_.stats().primary_hit.store(true, std::memory_order_relaxed);
    Color c = r.col;
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
        finite = finite && std::isfinite(c[i]);
        if (!(c[i] >= 0) || !std::isfinite(c[i])) c[i] = 0; // never a NaN or a negative in a picture
    }
    if (!finite) ren_.stats().nonfinite.add(); // warned of
    return c;
}

Color FrameRenderer::pixel(int x, int y) const {
    const uint64_t seed = pixel_seed(x, y, fo_.seed);
    const Jitter j = pixel_jitter(seed, fo_.pj);
    return trace_point(x + 0.5 + j.x, y + 0.5 + j.y, seed);
}

// Traces the chunk's grid into a buffer of rows r0..rlast and columns x0..xend, then keeps rows
// r0..r1 and columns [x0, x1) (the next chunk traces its own first column). The band above has
// traced this band's first grid row already: `top` holds what it traced there (null: nothing, the
// first band); the pixels this chunk traces on its last grid row go to `bottom` for the band below.
void FrameRenderer::render_chunk(int r0, int r1, int rlast, int x0, int x1, int xend, const EdgeRow* top,
                                 EdgeRow* bottom, std::vector<float>& out, uint8_t* traced,
                                 std::vector<GridCell>* cells_out) const {
    const int H = fo_.yres;
    const int W = xend - x0 + 1, nrows = rlast - r0 + 1;
    std::vector<float> buf(static_cast<size_t>(3) * W * nrows, 0.0f);
    std::vector<uint8_t> state(static_cast<size_t>(W) * nrows,
                               0); // 0 unset, 1 interpolated, 2 traced
    auto at = [&](int x, int r) { return &buf[3 * (static_cast<size_t>(r - r0) * W + x - x0)]; };
    auto st = [&](int x, int r) -> uint8_t& {
        return state[static_cast<size_t>(r - r0) * W + x - x0];
    };
    uint64_t n = 0;
    auto sample = [&](int x, int r) {
        if (st(x, r) == 2) return;
        Color c = pixel(x, H - 1 - r);
        float* p = at(x, r);
        p[0] = static_cast<float>(c.r);
        p[1] = static_cast<float>(c.g);
        p[2] = static_cast<float>(c.b);
        st(x, r) = 2;
        // Counted where it is kept: the next chunk traces its first column again, and the next
        // band takes this band's last row (EdgeRow).
        if (r <= r1 && x < x1) {
            ++n;
            if (traced) traced[static_cast<size_t>(r - r0) * fo_.xres + x] = 1; // a pixel of this chunk's alone
        }
    };
    std::vector<GridCell> cells;
    if (top) // the band above traced these: they are this chunk's to keep
        for (int x = x0; x <= xend; ++x) {
            if (!top->traced[x]) continue;
            std::copy(&top->rgb[3 * static_cast<size_t>(x)], &top->rgb[3 * static_cast<size_t>(x) + 3], at(x, r0));
            st(x, r0) = 2;
            if (x < x1) {
                ++n;
                if (traced) traced[x] = 1;
            }
        }
    const int step = std::max(1, fo_.ps);
    if (step == 1) {
        for (int r = r0; r <= r1; ++r)
            for (int x = x0; x <= xend; ++x)
                sample(x, r);
    } else {
        std::vector<int> cols;
        for (int x = x0; x < xend; x += step)
            cols.push_back(x);
        cols.push_back(xend);
        for (int x : cols) {
            sample(x, r0);
            sample(x, rlast);
        }
        const double md = fo_.pt, mp = fo_.predict;
        // smooth: the parent's new samples agreed with its corners' bilinear prediction (-Eb), so
        // this cell is interpolated unless the guide (split()) marks it.
        std::function<void(int, int, int, int, bool)> fill = [&](int xa, int xb, int ra, int rb, bool smooth) {
            if (xb - xa <= 1 && rb - ra <= 1) return;
            const float *c00 = at(xa, ra), *c10 = at(xb, ra), *c01 = at(xa, rb),
                        *c11 = at(xb, rb);
            // As rpict: only samples next to each other along a row or a column are compared.
            bool split = !smooth && fo_.contrast && (bigdiff(c00, c10, md) || bigdiff(c01, c11, md) ||
                                                     bigdiff(c00, c01, md) || bigdiff(c10, c11, md));
            if (!split && fo_.split) split = fo_.split(xa, ra, xb, rb);
            if (split) {
                int xm = (xa + xb) / 2, rm = (ra + rb) / 2;
                // The new samples against the corners' prediction: where all agree, the sub-cells
                // are smooth.
                auto agrees = [&](std::initializer_list<std::pair<int, int>> pts) {
                    if (!(mp > 0)) return false;
                    for (const auto& q : pts)
                        if (mispredicted(c00, c10, c01, c11, xa, ra, xb, rb, q.first, q.second,
                                         at(q.first, q.second), mp))
                            return false;
                    return true;
                };
                if (xb - xa > 1 && rb - ra > 1) {
                    sample(xm, ra);
                    sample(xm, rb);
                    sample(xa, rm);
                    sample(xb, rm);
                    sample(xm, rm);
                    const bool s = agrees({{xm, ra}, {xm, rb}, {xa, rm}, {xb, rm}, {xm, rm}});
                    fill(xa, xm, ra, rm, s);
                    fill(xm, xb, ra, rm, s);
                    fill(xa, xm, rm, rb, s);
                    fill(xm, xb, rm, rb, s);
                } else if (xb - xa > 1) {
                    sample(xm, ra);
                    sample(xm, rb);
                    const bool s = agrees({{xm, ra}, {xm, rb}});
                    fill(xa, xm, ra, rb, s);
                    fill(xm, xb, ra, rb, s);
                } else {
                    sample(xa, rm);
                    sample(xb, rm);
                    const bool s = agrees({{xa, rm}, {xb, rm}});
                    fill(xa, xb, ra, rm, s);
                    fill(xa, xb, rm, rb, s);
                }
                return;
            }
            if (cells_out) cells.push_back(GridCell{xa, ra, xb, rb});
            // Bilinear interpolation of every pixel of the cell not traced.
            for (int r = ra; r <= rb; ++r)
                for (int x = xa; x <= xb; ++x) {
                    if (st(x, r) != 0) continue;
                    bilinear_at(c00, c10, c01, c11, xa, ra, xb, rb, x, r, at(x, r));
                    st(x, r) = 1;
                }
        };
        for (size_t k = 0; k + 1 < cols.size(); ++k)
            fill(cols[k], cols[k + 1], r0, rlast, false);
    }
    traced_.fetch_add(n);
    if (bottom && rlast > r1) // this chunk's own columns of the band below's first row
        for (int x = x0; x < x1; ++x) {
            bottom->traced[x] = st(x, rlast) == 2;
            if (bottom->traced[x]) std::copy(at(x, rlast), at(x, rlast) + 3, &bottom->rgb[3 * static_cast<size_t>(x)]);
        }
    if (cells_out && !cells.empty()) {
        std::lock_guard<std::mutex> lk(record_mu_);
        cells_out->insert(cells_out->end(), cells.begin(), cells.end());
    }
    const int w = x1 - x0;
    out.resize(static_cast<size_t>(3) * w * (r1 - r0 + 1));
    for (int r = r0; r <= r1; ++r)
        std::copy(at(x0, r), at(x0, r) + 3 * w, &out[3 * static_cast<size_t>(r - r0) * w]);
}

void FrameRenderer::run_chunks(int waves, int per_wave, int threads,
                               const std::function<void(int, int)>& work,
                               const std::function<void(int)>& wave_done,
                               const std::atomic<bool>* stop) const {
    if (waves <= 0 || per_wave <= 0) return;
    const uint32_t base = next_wave_;
    next_wave_ = base + static_cast<uint32_t>(waves);
    const size_t pw = static_cast<size_t>(per_wave), total = static_cast<size_t>(waves) * pw;
    auto key = [&](size_t i) {
        return i < total ? chunk_key(base + static_cast<uint32_t>(i / pw), static_cast<uint32_t>(i % pw))
                         : chunk_key(next_wave_, 0);
    };
    done_before_.store(key(0), std::memory_order_release);
    // Chunk states, 0 waiting, 1 running, 2 done, from the first one not done on (those before
    // it are done): a window some waves deep, not the whole picture's.
    std::deque<uint8_t> window;
    size_t window_base = 0;
    uint8_t done = 2;
    auto state = [&](size_t i) -> uint8_t& {
        if (i < window_base) return done = 2;
        while (window_base + window.size() <= i)
            window.push_back(0);
        return window[i - window_base];
    };
    std::vector<size_t> left(static_cast<size_t>(waves), pw);
    size_t first_todo = 0, first_undone = 0;
    std::mutex mu;
    std::condition_variable cv;
    bool failed = false;
    std::exception_ptr failure;
    const int nt = std::max(1, threads);
    int workers_left = nt;
    size_t handed = 0; // waves whose wave_done has returned
    // Chunk i may start once the three chunks above it are done: then its whole cone is.
    auto ready = [&](size_t i) {
        if (i < pw) return true;
        const size_t w = i / pw, k = i % pw, row = (w - 1) * pw;
        for (size_t j = row + (k > 0 ? k - 1 : 0); j <= row + std::min(pw - 1, k + 1); ++j)
            if (state(j) != 2) return false;
        return true;
    };
    auto worker = [&] {
        std::unique_lock<std::mutex> lk(mu);
        while (!failed && !(stop && stop->load()) && first_todo < total) {
            // Chunks per_wave - 1 waves or more below the first one not done have it in their cone.
            // Counted from the last wave handed out instead where wave_done lags (a caller that
            // writes slower than the threads trace): the waves in flight, and their memory, stay
            // per_wave deep.
            const size_t limit = std::min(total, (std::min(first_undone / pw, handed) + pw) * pw);
            size_t pick = total;
            for (size_t i = first_todo; i < limit && pick == total; ++i)
                if (state(i) == 0 && ready(i)) pick = i;
            if (pick == total) { // a running chunk will finish and wake us
                cv.wait(lk);
                continue;
            }
            state(pick) = 1;
            while (first_todo < total && state(first_todo) != 0)
                ++first_todo;
            lk.unlock();
            try {
                AmbientChunk c;
                c.wave = base + static_cast<uint32_t>(pick / pw);
                c.index = static_cast<uint32_t>(pick % pw);
                c.per_wave = static_cast<uint32_t>(pw);
                c.first_wave = base;
                c.done_before = &done_before_;
                AmbientChunkScope scope(c);
                work(static_cast<int>(pick / pw), static_cast<int>(pick % pw));
            } catch (...) {
                lk.lock();
                if (!failure) failure = std::current_exception();
                failed = true;
                break;
            }
            lk.lock();
            state(pick) = 2;
            --left[pick / pw];
            while (first_undone < total && state(first_undone) == 2)
                ++first_undone;
            for (; window_base < first_undone; ++window_base)
                if (!window.empty()) window.pop_front();
            done_before_.store(key(first_undone), std::memory_order_release);
            cv.notify_all();
        }
        --workers_left;
        cv.notify_all();
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < nt; ++i)
        pool.emplace_back(worker);
    auto finish = [&] {
        {
            std::lock_guard<std::mutex> lk(mu);
            failed = true;
        }
        cv.notify_all();
        for (auto& t : pool)
            t.join();
    };
    try {
        for (size_t w = 0; w < left.size(); ++w) {
            {
                std::unique_lock<std::mutex> lk(mu);
                cv.wait(lk, [&] { return left[w] == 0 || failed || workers_left == 0; });
                if (left[w] != 0) break;
            }
            if (wave_done) wave_done(static_cast<int>(w));
            {
                std::lock_guard<std::mutex> lk(mu);
                handed = w + 1;
            }
            cv.notify_all();
        }
    } catch (...) {
        finish();
        throw;
    }
    {
        std::unique_lock<std::mutex> lk(mu);
        cv.wait(lk, [&] { return workers_left == 0; });
    }
    for (auto& t : pool)
        t.join();
    if (failure) std::rethrow_exception(failure);
}

void FrameRenderer::warm_up(int threads) const {
    const RenderOptions& o = ren_.options();
    if (warm_ || o.ab < 2 || !(o.aa > kFtiny)) return;
    warm_ = true;
    // An 8 x 8 grid of pixels: first its 3 x 3 points (1, 4, 7) in one chunk, whose secondary
    // records every later chunk sees, then the rest in one chunk per grid row, in parallel.
    constexpr int kGrid = 8;
    const int W = fo_.xres, H = fo_.yres;
    auto point = [&](int i, int j) {
        pixel((2 * i + 1) * W / (2 * kGrid), H - 1 - (2 * j + 1) * H / (2 * kGrid));
    };
    auto seed = [](int i) { return i % 3 == 1; };
    run_chunks(
        1, 1, threads,
        [&](int, int) {
            for (int j = 0; j < kGrid; ++j)
                for (int i = 0; i < kGrid; ++i)
                    if (seed(i) && seed(j)) point(i, j);
        },
        nullptr, nullptr);
    run_chunks(
        1, kGrid, threads,
        [&](int, int j) {
            for (int i = 0; i < kGrid; ++i)
                if (!seed(i) || !seed(j)) point(i, j);
        },
        nullptr, nullptr);
}

void FrameRenderer::render(int first_row, const std::function<void(int, const float*)>& emit,
                           const std::atomic<bool>* stop) {
    const int H = fo_.yres, W = fo_.xres;
    const int step = std::max(1, fo_.ps);
    // Bands: rows [b*step, (b+1)*step) with the next grid row as their lower sampled edge.
    // With -ps 1 a band is a few rows. Chunks: spans of a band about kChunkWidth wide; with -ps a
    // whole number of grid cells each, sharing their edge columns.
    const int band_rows = band_height(step);
    const int start = (first_row / band_rows) * band_rows;
    if (start >= H || W <= 0) return;
    const int nb = (H - start + band_rows - 1) / band_rows;
    const int span = chunk_span(step);
    const int per_wave =
        step == 1 ? (W + span - 1) / span : std::max(1, (W - 1 + span - 1) / span);
    // A tile: the chunks whose columns reach it, in the bands from the one above it (-ps N: that
    // band's last grid row is the tile's first band's first row, and which of its pixels are
    // traced there decides which the tile interpolates) to its last; the others are empty, so
    // that every chunk keeps its place (wave, index) in the whole picture.
    const TileRect all{0, 0, W, H};
    const TileRect reg = fo_.region.empty() ? all : fo_.region;
    const int band_lo = std::max(0, (reg.y0 - start) / band_rows - (step > 1 ? 1 : 0));
    const int band_hi = (reg.y1 - 1 - start) / band_rows;
    auto chunk_x0 = [&](int k) { return k * span; };
    auto chunk_x1 = [&](int k) { return k + 1 == per_wave ? W : (k + 1) * span; };
    auto wanted = [&](int b, int k) {
        return b >= band_lo && b <= band_hi && chunk_x1(k) > reg.x0 && chunk_x0(k) < reg.x1;
    };
    // A band's pixels from its first finished chunk until it is written, and what it traced on
    // its last grid row (the next band's first) until the next band is done: only the bands in
    // flight hold memory, whatever the picture's height. (Chunk (b, k) starts once chunks
    // (b-1, k-1..k+1) are done, so the columns of the row above it reads are all there.)
    std::map<int, std::vector<float>> bands;
    std::map<int, EdgeRow> edges;
    // With a record, each band's traced flags and cells, until the band is written.
    struct BandRecord {
        std::vector<uint8_t> traced;
        std::vector<GridCell> cells;
    };
    std::map<int, BandRecord> recs;
    std::mutex mu;
    warm_up(fo_.threads);
    run_chunks(
        nb, per_wave, fo_.threads,
        [&](int b, int k) {
            if (!wanted(b, k)) return;
            const int r0 = start + b * band_rows;
            const int r1 = std::min(H - 1, r0 + band_rows - 1);
            const int rlast = step == 1 ? r1 : std::min(H - 1, r0 + band_rows);
            const int x0 = chunk_x0(k), x1 = chunk_x1(k);
            const int xend = step == 1 || k + 1 == per_wave ? x1 - 1 : x1;
            std::vector<float> out;
            const EdgeRow* top = nullptr;
            EdgeRow* bottom = nullptr;
            if (step > 1) {
                std::lock_guard<std::mutex> lk(mu); // map nodes stay put while others are added
                if (b > band_lo) top = &edges.at(b - 1);
                bottom = &edges[b];
                if (bottom->traced.empty()) {
                    bottom->rgb.assign(static_cast<size_t>(3) * W, 0.0f);
                    bottom->traced.assign(static_cast<size_t>(W), 0);
                }
            }
            BandRecord* rec = nullptr;
            if (record_) {
                std::lock_guard<std::mutex> lk(mu);
                rec = &recs[b];
                if (rec->traced.empty()) rec->traced.assign(static_cast<size_t>(W) * (r1 - r0 + 1), 0);
            }
            render_chunk(r0, r1, rlast, x0, x1, xend, top, bottom, out, rec ? rec->traced.data() : nullptr,
                         rec ? &rec->cells : nullptr);
            if (!small_sources_.empty()) small_sources_.draw(r0, r1, x0, x1, out.data());
            float* band;
            {
                std::lock_guard<std::mutex> lk(mu);
                std::vector<float>& v = bands[b];
                if (v.empty()) v.assign(static_cast<size_t>(3) * W * (r1 - r0 + 1), 0.0f);
                band = v.data();
            }
            const int w = x1 - x0;
            for (int r = r0; r <= r1; ++r)
                std::copy(&out[3 * static_cast<size_t>(r - r0) * w],
                          &out[3 * static_cast<size_t>(r - r0 + 1) * w],
                          band + 3 * (static_cast<size_t>(r - r0) * W + x0));
        },
        [&](int b) {
            const int r0 = start + b * band_rows;
            const int r1 = std::min(H - 1, r0 + band_rows - 1);
            std::vector<float> band;
            {
                std::lock_guard<std::mutex> lk(mu);
                band.swap(bands[b]);
                bands.erase(b);
                if (b > 0) edges.erase(b - 1); // read by band b only
            }
            if (band.empty()) return; // a band outside the tile
            for (int r = std::max({r0, first_row, reg.y0}); r <= std::min(r1, reg.y1 - 1); ++r) {
                emit(r, &band[3 * (static_cast<size_t>(r - r0) * W + reg.x0)]);
                rows_done_.fetch_add(1);
            }
            if (record_) {
                BandRecord rec;
                {
                    std::lock_guard<std::mutex> lk(mu);
                    rec = std::move(recs[b]);
                    recs.erase(b);
                }
                if (record_->band && !rec.traced.empty()) record_->band(r0, r1, rec.traced, rec.cells);
            }
        },
        stop);
}

} // namespace rt
