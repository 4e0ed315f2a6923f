// frame.cpp: pixels, rpict's adaptive sampling (-ps spacing, -pt threshold: bisect where samples
// differ, interpolate where they agree) and in-order scanline output from a thread pool.
#include "rtrace_core/frame.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace rt {

uint64_t pixel_seed(int x, int y, uint64_t seed) {
    uint64_t h = seed ^ 0x51AFD7ED558CCD6Bull;
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(x)) * 0xD6E8FEB86659FD93ull;
    h = (h ^ (h >> 32)) * 0xC4CEB9FE1A85EC53ull;
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(y)) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 32);
}

FrameRenderer::FrameRenderer(const Renderer& ren, const View& view, const FrameOptions& fo)
    : ren_(ren), view_(view), fo_(fo) {}

Color FrameRenderer::trace_point(double px, double py, uint64_t seed) const {
    Rng rng(seed);
    Vec3 org, dir;
    double tmax = view_.ray(px / fo_.xres, py / fo_.yres, org, dir);
    if (tmax < -kFtiny) return Color();
    Ray r = ren_.primary(org, dir, tmax, &rng);
    ren_.stats().primary_rays.fetch_add(1, std::memory_order_relaxed);
    ren_.trace(r);
    Color c = r.col;
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= 0) || !std::isfinite(c[i]))
            c[i] = 0; // never a NaN or a negative in a picture
    return c;
}

Color FrameRenderer::pixel(int x, int y) const {
    uint64_t seed = pixel_seed(x, y, fo_.seed);
    Rng jr(seed ^ 0xA5A5A5A5ull);
    double jx = fo_.pj > 0 ? fo_.pj * (0.5 - jr.next()) : 0.0;
    double jy = fo_.pj > 0 ? fo_.pj * (0.5 - jr.next()) : 0.0;
    return trace_point(x + 0.5 + jx, y + 0.5 + jy, seed);
}

// Renders file rows r0..rlast inclusive (r0 and rlast are sampled grid rows) into out, which holds
// (rlast - r0 + 1) rows.
void FrameRenderer::render_band(int r0, int r1, int rlast, std::vector<float>& out) const {
    const int W = fo_.xres, H = fo_.yres;
    const int nrows = rlast - r0 + 1;
    out.assign(static_cast<size_t>(3) * W * nrows, 0.0f);
    std::vector<uint8_t> state(static_cast<size_t>(W) * nrows,
                               0); // 0 unset, 1 interpolated, 2 traced
    auto at = [&](int x, int r) { return &out[3 * (static_cast<size_t>(r - r0) * W + x)]; };
    auto st = [&](int x, int r) -> uint8_t& { return state[static_cast<size_t>(r - r0) * W + x]; };
    uint64_t n = 0;
    auto sample = [&](int x, int r) {
        if (st(x, r) == 2) return;
        Color c = pixel(x, H - 1 - r);
        float* p = at(x, r);
        p[0] = static_cast<float>(c.r);
        p[1] = static_cast<float>(c.g);
        p[2] = static_cast<float>(c.b);
        st(x, r) = 2;
        ++n;
    };
    const int step = std::max(1, fo_.ps);
    if (step == 1) {
        for (int r = r0; r <= r1; ++r)
            for (int x = 0; x < W; ++x)
                sample(x, r);
        traced_.fetch_add(n);
        return;
    }
    std::vector<int> cols;
    for (int x = 0; x < W; x += step)
        cols.push_back(x);
    if (cols.back() != W - 1) cols.push_back(W - 1);
    for (int x : cols) {
        sample(x, r0);
        sample(x, rlast);
    }
    const double md = fo_.pt;
    std::function<void(int, int, int, int)> fill = [&](int xa, int xb, int ra, int rb) {
        if (xb - xa <= 1 && rb - ra <= 1) return;
        const float *c00 = at(xa, ra), *c10 = at(xb, ra), *c01 = at(xa, rb), *c11 = at(xb, rb);
        // As rpict: only samples next to each other along a row or a column are compared.
        bool split = bigdiff(c00, c10, md) || bigdiff(c01, c11, md) || bigdiff(c00, c01, md) ||
                     bigdiff(c10, c11, md);
        if (split) {
            int xm = (xa + xb) / 2, rm = (ra + rb) / 2;
            if (xb - xa > 1 && rb - ra > 1) {
                sample(xm, ra);
                sample(xm, rb);
                sample(xa, rm);
                sample(xb, rm);
                sample(xm, rm);
                fill(xa, xm, ra, rm);
                fill(xm, xb, ra, rm);
                fill(xa, xm, rm, rb);
                fill(xm, xb, rm, rb);
            } else if (xb - xa > 1) {
                sample(xm, ra);
                sample(xm, rb);
                fill(xa, xm, ra, rb);
                fill(xm, xb, ra, rb);
            } else {
                sample(xa, rm);
                sample(xb, rm);
                fill(xa, xb, ra, rm);
                fill(xa, xb, rm, rb);
            }
            return;
        }
        // Bilinear interpolation of every pixel of the cell not traced.
        for (int r = ra; r <= rb; ++r) {
            double v = rb > ra ? static_cast<double>(r - ra) / (rb - ra) : 0.0;
            for (int x = xa; x <= xb; ++x) {
                if (st(x, r) != 0) continue;
                double u = xb > xa ? static_cast<double>(x - xa) / (xb - xa) : 0.0;
                float* p = at(x, r);
                for (int i = 0; i < 3; ++i)
                    p[i] = static_cast<float>((1 - u) * (1 - v) * c00[i] + u * (1 - v) * c10[i] +
                                              (1 - u) * v * c01[i] + u * v * c11[i]);
                st(x, r) = 1;
            }
        }
    };
    for (size_t k = 0; k + 1 < cols.size(); ++k)
        fill(cols[k], cols[k + 1], r0, rlast);
    traced_.fetch_add(n);
}

void FrameRenderer::render(int first_row, const std::function<void(int, const float*)>& emit,
                           const std::atomic<bool>* stop) {
    const int H = fo_.yres, W = fo_.xres;
    const int step = std::max(1, fo_.ps);
    // Bands: rows [b*step, (b+1)*step) with the next grid row as their lower sampled edge.
    // With -ps 1 a band is a few rows, enough work per task.
    const int band_rows = step == 1 ? 4 : step;
    int start = (first_row / band_rows) * band_rows;
    std::vector<int> starts;
    for (int r = start; r < H; r += band_rows)
        starts.push_back(r);
    const size_t nb = starts.size();
    std::vector<std::vector<float>> results(nb);
    std::vector<char> ready(nb, 0);
    std::mutex mu;
    std::condition_variable cv;
    std::atomic<size_t> next{0};
    std::atomic<bool> abort{false};
    int nt = std::max(1, fo_.threads);
    int workers_left = nt;
    auto worker = [&]() {
        for (;;) {
            size_t b = (abort.load() || (stop && stop->load())) ? nb : next.fetch_add(1);
            if (b >= nb) {
                std::lock_guard<std::mutex> lk(mu);
                --workers_left;
                cv.notify_all();
                return;
            }
            int r0 = starts[b];
            int r1 = std::min(H - 1, r0 + band_rows - 1);
            int rlast = step == 1 ? r1 : std::min(H - 1, r0 + band_rows);
            std::vector<float> out;
            render_band(r0, r1, rlast, out);
            {
                std::lock_guard<std::mutex> lk(mu);
                results[b] = std::move(out);
                ready[b] = 1;
            }
            cv.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < nt; ++i)
        pool.emplace_back(worker);
    try {
        for (size_t b = 0; b < nb; ++b) {
            std::vector<float> band;
            {
                std::unique_lock<std::mutex> lk(mu);
                cv.wait(lk,
                        [&] { return ready[b] || (stop && stop->load()) || workers_left == 0; });
                if (!ready[b]) break;
                band = std::move(results[b]);
            }
            int r0 = starts[b];
            int r1 = std::min(H - 1, r0 + band_rows - 1);
            for (int r = std::max(r0, first_row); r <= r1; ++r) {
                emit(r, &band[3 * static_cast<size_t>(r - r0) * W]);
                rows_done_.fetch_add(1);
            }
        }
    } catch (...) {
        abort = true;
        for (auto& t : pool)
            t.join();
        throw;
    }
    for (auto& t : pool)
        t.join();
}

} // namespace rt
