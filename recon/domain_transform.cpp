// domain_transform.cpp: the recursive filter of the domain transform on normalized-convolution
// planes, and the guide's transformed distances (Gastal and Oliveira 2011).
#include "recon/domain_transform.h"

#include "recon/parallel.h"

#include <algorithm>
#include <cmath>

namespace rt::recon {

namespace {

constexpr double kEdge = 1e12; // transformed distance across an id change: nothing crosses it

// The feedback coefficient a of pass `it` (1-based) of `iterations`: its standard deviation is
// the paper's eq. 14, sigma_i = sigma sqrt(3) 2^(N-i) / sqrt(4^N - 1), and a is chosen so that
// the discrete kernel a^|j| has that variance exactly, 2a / (1 - a)^2 = sigma_i^2 (the paper's
// exp(-sqrt(2) / sigma_i) is the continuous kernel's, 10% narrower at sigma_i = 2).
double feedback(double sigma, int it, int iterations) {
    const double si = sigma * std::sqrt(3.0) * std::pow(2.0, iterations - it) /
                      std::sqrt(std::pow(4.0, iterations) - 1.0);
    const double v = si * si;
    return (v + 1.0 - std::sqrt(2.0 * v + 1.0)) / v;
}

// One pass of the kernel a^t along n positions, `stride` floats apart, each holding m pixels side
// by side (a block of columns; 1 along a row) of 4 channels: w[j * m + q] = a^(t_j - t_(j-1)) is
// the weight between position j and j - 1 of pixel q (j = 0 unused). Forward,
// F[j] = I[j] + w[j] F[j-1]; backward without the centre, B[j] = w[j+1] (I[j+1] + B[j+1]); the
// result is s (F + B). `orig` (4 m n floats) keeps the input, which the backward pass needs after
// F has replaced it, and `b` (4 m floats) is scratch.
void kernel_lines(float* v, size_t stride, int n, int m, const float* w, float* orig, float* b,
                  float s) {
    const int L = 4 * m;
    for (int k = 0; k < L; ++k)
        orig[k] = v[k];
    for (int j = 1; j < n; ++j) {
        float* __restrict c = v + j * stride;
        const float* __restrict p = c - stride;
        float* __restrict o = orig + static_cast<size_t>(j) * L;
        const float* __restrict wj = w + static_cast<size_t>(j) * m;
        for (int k = 0; k < L; ++k) {
            o[k] = c[k];
            c[k] += wj[k >> 2] * p[k];
        }
    }
    std::fill(b, b + L, 0.0f);
    for (int j = n - 1; j >= 0; --j) {
        float* __restrict c = v + j * stride;
        const float* __restrict o = orig + static_cast<size_t>(j) * L;
        const float* __restrict wj = w + static_cast<size_t>(j) * m;
        for (int k = 0; k < L; ++k) {
            const float f = c[k];
            c[k] = s * (f + b[k]);
            b[k] = wj[k >> 2] * (o[k] + b[k]);
        }
    }
}

} // namespace

void guide_distances(const GBuffer& g, const NconvOptions& o, double sigma, std::vector<double>& dx,
                     std::vector<double>& dy) {
    const int W = g.width, H = g.height;
    auto dist = [&](size_t i, size_t j) {
        if (!g.id.empty() && g.id[i] != g.id[j]) return kEdge;
        double s = 0.0;
        if (!g.depth.empty()) {
            double a = g.depth[i], b = g.depth[j];
            bool fa = std::isfinite(a), fb = std::isfinite(b);
            if (fa != fb) return kEdge; // geometry against background
            if (fa) {
                double m = std::max(std::fabs(a), std::fabs(b));
                if (m > 0.0) s += std::fabs(a - b) / (m * o.depth_tolerance);
            }
        }
        if (!g.normal.empty()) {
            double d = 0.0;
            for (int k = 0; k < 3; ++k)
                d += std::fabs(g.normal[3 * i + k] - g.normal[3 * j + k]);
            if (std::isfinite(d)) s += d / o.normal_tolerance;
        }
        if (!g.albedo.empty()) {
            double d = 0.0;
            for (int k = 0; k < 3; ++k)
                d += std::fabs(g.albedo[3 * i + k] - g.albedo[3 * j + k]);
            if (std::isfinite(d)) s += d / o.albedo_tolerance;
        }
        if (!g.edges.empty() && (g.edges[i] > o.edge_threshold) != (g.edges[j] > o.edge_threshold))
            s += o.edge_weight;
        return 1.0 + sigma * s;
    };
    const size_t n = static_cast<size_t>(W) * H;
    dx.assign(n, 1.0);
    dy.assign(n, 1.0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            size_t i = static_cast<size_t>(y) * W + x;
            if (x > 0) dx[i] = dist(i, i - 1);
            if (y > 0) dy[i] = dist(i, i - W);
        }
}

void recursive_filter(Plane4& p, const std::vector<double>& dx, const std::vector<double>& dy,
                      double sigma, int iterations, int threads) {
    const int W = p.width, H = p.height;
    if (W == 0 || H == 0 || !(sigma > 0.0) || iterations < 1) return;
    for (int it = 1; it <= iterations; ++it) {
        const double a = feedback(sigma, it, iterations), k = -std::log(a);
        const float s = static_cast<float>((1.0 - a) / (1.0 + a));
        // Rows, each on its own.
        parallel_for(
            H, threads,
            [&](long y0, long y1) {
                std::vector<float> w(static_cast<size_t>(W)), orig(4 * static_cast<size_t>(W)),
                    b(4);
                for (long y = y0; y < y1; ++y) {
                    const double* d = &dx[static_cast<size_t>(y) * W];
                    for (int x = 1; x < W; ++x)
                        w[static_cast<size_t>(x)] = static_cast<float>(std::exp(-k * d[x]));
                    kernel_lines(p.px(0, static_cast<int>(y)), 4, W, 1, w.data(), orig.data(),
                                 b.data(), s);
                }
            },
            16);
        // Columns, kBlock side by side so that each row is read as one contiguous run.
        constexpr int kBlock = 16;
        const int nblocks = (W + kBlock - 1) / kBlock;
        parallel_for(nblocks, threads, [&](long b0, long b1) {
            std::vector<float> w(static_cast<size_t>(H) * kBlock),
                orig(4 * static_cast<size_t>(H) * kBlock), b(4 * kBlock);
            for (long bi = b0; bi < b1; ++bi) {
                const int x0 = static_cast<int>(bi) * kBlock, nx = std::min(kBlock, W - x0);
                for (int y = 1; y < H; ++y)
                    for (int j = 0; j < nx; ++j)
                        w[static_cast<size_t>(y) * nx + j] = static_cast<float>(
                            std::exp(-k * dy[static_cast<size_t>(y) * W + x0 + j]));
                kernel_lines(p.px(x0, 0), 4 * static_cast<size_t>(W), H, nx, w.data(), orig.data(),
                             b.data(), s);
            }
        });
    }
}

double recursive_filter_peak(double sigma, int iterations) {
    if (!(sigma > 0.0) || iterations < 1) return 1.0;
    // An impulse in the middle of an edge-free line long enough that the borders do not reach
    // it; on such a plane the horizontal and vertical passes commute, so the 2-D peak is the
    // square of the 1-D one.
    const int r = static_cast<int>(std::min(12.0 * sigma + 8.0, 262144.0));
    const int n = 2 * r + 1;
    std::vector<float> v(4 * static_cast<size_t>(n), 0.0f), w(static_cast<size_t>(n)),
        orig(v.size()), b(4);
    v[4 * static_cast<size_t>(r)] = 1.0f;
    for (int it = 1; it <= iterations; ++it) {
        const double a = feedback(sigma, it, iterations);
        std::fill(w.begin(), w.end(), static_cast<float>(a));
        kernel_lines(v.data(), 4, n, 1, w.data(), orig.data(), b.data(),
                     static_cast<float>((1.0 - a) / (1.0 + a)));
    }
    const double c = v[4 * static_cast<size_t>(r)];
    return c * c;
}

} // namespace rt::recon
