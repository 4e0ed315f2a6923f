// nconv.cpp: normalized convolution (Knutsson and Westin 1993) with a certainty pyramid for
// stability, its variable-scale and edge-aware variants, and OIIO push-pull as a baseline.
#include "recon/nconv.h"

#include "recon/domain_transform.h"
#include "recon/filter.h"
#include "recon/parallel.h"
#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"
#include "selective/guide.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace rt::recon {

namespace {

// First-order correction: the largest change, relative to the estimate, taken for a slope.
constexpr double kMaxCorrection = 0.25;

Plane4 certainty_planes(const Picture& p) {
    Plane4 q(p.width, p.height);
    const size_t n = static_cast<size_t>(p.width) * p.height;
    for (size_t i = 0; i < n; ++i) {
        if (!p.sampled[i]) continue;
        float* d = &q.v[4 * i];
        for (int k = 0; k < 3; ++k)
            d[k] = std::max(0.0f, p.rgb[3 * i + k]);
        d[3] = 1.0f;
    }
    return q;
}

// Level 1 of the pyramid straight from the samples: what downsample_sum(certainty_planes(p))
// gives, without building the full-resolution planes a second time.
Plane4 certainty_half(const Picture& p) {
    Plane4 q((p.width + 1) / 2, (p.height + 1) / 2);
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            size_t i = static_cast<size_t>(y) * p.width + x;
            if (!p.sampled[i]) continue;
            float* d = q.px(x / 2, y / 2);
            for (int k = 0; k < 3; ++k)
                d[k] += std::max(0.0f, p.rgb[3 * i + k]);
            d[3] += 1.0f;
        }
    return q;
}

double min_certainty(const Plane4& p) {
    double m = std::numeric_limits<double>::infinity();
    const size_t n = static_cast<size_t>(p.width) * p.height;
    for (size_t i = 0; i < n; ++i)
        m = std::min(m, static_cast<double>(p.v[4 * i + 3]));
    return m;
}

// One level of the pyramid composed over the coarser level's result `c` (cw x ch): weight
// min(1, D / tau) for this level's normalized convolution, the rest from `c` sampled bilinearly
// with pixel centres aligned (this level's pixel x sits at (x - 0.5) / 2 on the coarser grid),
// clamped at the borders. The coarser value is only computed where it is needed.
std::vector<float> compose_level(const Plane4& lv, double tau, const std::vector<float>& c, int cw,
                                 int ch, int threads) {
    const int w = lv.width, h = lv.height;
    std::vector<float> out(3 * static_cast<size_t>(w) * h);
    parallel_for(
        h, threads,
        [&](long y0, long y1) {
            for (long y = y0; y < y1; ++y) {
                double v = std::min(std::max((y - 0.5) / 2.0, 0.0), static_cast<double>(ch - 1));
                int ya = static_cast<int>(v), yb = std::min(ya + 1, ch - 1);
                double fy = v - ya;
                for (int x = 0; x < w; ++x) {
                    const float* p = lv.px(x, static_cast<int>(y));
                    float* o = &out[3 * (static_cast<size_t>(y) * w + x)];
                    const double d = p[3];
                    if (d >= tau) {
                        const float inv = static_cast<float>(1.0 / d);
                        for (int k = 0; k < 3; ++k)
                            o[k] = p[k] * inv;
                        continue;
                    }
                    double u =
                        std::min(std::max((x - 0.5) / 2.0, 0.0), static_cast<double>(cw - 1));
                    int xa = static_cast<int>(u), xb = std::min(xa + 1, cw - 1);
                    double fx = u - xa;
                    const float* q00 = &c[3 * (static_cast<size_t>(ya) * cw + xa)];
                    const float* q01 = &c[3 * (static_cast<size_t>(ya) * cw + xb)];
                    const float* q10 = &c[3 * (static_cast<size_t>(yb) * cw + xa)];
                    const float* q11 = &c[3 * (static_cast<size_t>(yb) * cw + xb)];
                    const double a = d > 0.0 ? d / tau : 0.0;
                    for (int k = 0; k < 3; ++k) {
                        double coarse = (1 - fy) * ((1 - fx) * q00[k] + fx * q01[k]) +
                                        fy * ((1 - fx) * q10[k] + fx * q11[k]);
                        double nc = d > 0.0 ? p[k] / d : 0.0;
                        o[k] = static_cast<float>(a * nc + (1 - a) * coarse);
                    }
                }
            }
        },
        16);
    return out;
}

// Blends normalized convolution at one level over the coarser result: weight min(1, D / tau),
// so a pixel divides by its certainty only where that is at least tau.
void blend_level(const Plane4& level, double tau, std::vector<float>& coarser_up) {
    const size_t n = static_cast<size_t>(level.width) * level.height;
    for (size_t i = 0; i < n; ++i) {
        const float* p = &level.v[4 * i];
        double d = p[3];
        if (!(d > 0.0)) continue;
        double a = std::min(1.0, d / tau);
        for (int k = 0; k < 3; ++k) {
            double nc = p[k] / d;
            coarser_up[3 * i + k] = static_cast<float>(a * nc + (1 - a) * coarser_up[3 * i + k]);
        }
    }
}

// Each pixel enters the next pyramid level with a certainty of at most 1 (its samples' mean),
// as push-pull does: a dense cluster of samples (an edge) then weighs like any other covered
// pixel and does not swamp its sparse neighbours.
void saturate(Plane4& p) {
    for (size_t i = 0; i < static_cast<size_t>(p.width) * p.height; ++i) {
        float* q = &p.v[4 * i];
        if (q[3] > 1.0f) {
            float inv = 1.0f / q[3];
            for (int k = 0; k < 4; ++k)
                q[k] *= inv;
        }
    }
}

// Normalized convolution on a pyramid: level k is the certainty planes summed over 2x2 blocks of
// level k-1 (certainties saturated at 1) and blurred with the same width in its own pixels
// (2^k sigma at full resolution). Coarser levels are built only while some pixel's certainty is
// below tau; each pixel then takes the finest level where its certainty reaches tau (blended),
// so no division by almost zero.
std::vector<float> pyramid_nc(const Picture& work, double sigma, double tau, int threads,
                              int* levels) {
    const std::vector<int> widths = box_widths(sigma);
    std::vector<Plane4> pyr;
    Plane4 cur = certainty_planes(work);
    for (int level = 0;; ++level) {
        bool can_go = cur.width > 1 || cur.height > 1;
        // Level 0 is blurred in place (it is rebuilt if a coarser level turns out to be needed);
        // the smaller levels keep their unblurred planes for the next downsampling.
        Plane4 blurred = level == 0 ? std::move(cur) : cur;
        box_blur(blurred, widths, threads);
        bool done = !can_go || min_certainty(blurred) >= tau;
        if (!done) {
            cur = level == 0 ? certainty_half(work) : downsample_sum(cur);
            saturate(cur);
        }
        pyr.push_back(std::move(blurred));
        if (done) break;
    }
    if (levels) *levels = static_cast<int>(pyr.size());
    // The coarsest level divides wherever it can (with at least one sample, its certainty is
    // positive everywhere it was built for, and the 1x1 level always is).
    const Plane4& top = pyr.back();
    const size_t ntop = static_cast<size_t>(top.width) * top.height;
    std::vector<float> out(3 * ntop, 0.0f);
    parallel_for(
        static_cast<long>(ntop), threads,
        [&](long b, long e) {
            for (long i = b; i < e; ++i) {
                const float* q = &top.v[4 * static_cast<size_t>(i)];
                if (q[3] > 0.0f) {
                    const float inv = 1.0f / q[3];
                    for (int k = 0; k < 3; ++k)
                        out[3 * static_cast<size_t>(i) + k] = q[k] * inv;
                }
            }
        },
        1 << 16);
    for (int k = static_cast<int>(pyr.size()) - 2; k >= 0; --k) {
        const Plane4& up = pyr[static_cast<size_t>(k) + 1];
        out = compose_level(pyr[static_cast<size_t>(k)], tau, out, up.width, up.height, threads);
    }
    return out;
}

// The first-order correction of a zeroth-order (normalized convolution) estimate R0: where the
// samples that a pixel's window holds sit off-centre (beside an edge, where the leaves change
// size), R0 is the value at their weighted mean position m rather than at the pixel x, so
// R1 = R0 - grad(R0) . (m - x). m comes from the same filter applied to the sample positions;
// the gradient is a central difference of R0 between neighbours on the same side of every edge
// (one-sided beside an edge, none across one), and the result stays within the estimates of the
// pixel and those neighbours. Only where the pixel's own window was used (certainty at least tau).
// `filter` is the method's own edge-aware filter (box domain transform for ea, the recursive one
// for dt), so that m is the mean position of the very weights R0 used.
void first_order_correction(const Picture& work, const std::vector<double>& dx,
                            const std::vector<double>& dy, double sigma, double tau,
                            const NconvOptions& o, const std::function<void(Plane4&)>& filter,
                            std::vector<float>& rgb) {
    const int W = work.width, H = work.height;
    Plane4 q(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = static_cast<size_t>(y) * W + x;
            if (!work.sampled[i]) continue;
            float* d = &q.v[4 * i];
            // Positions relative to the picture's centre keep float rounding small.
            d[0] = static_cast<float>(x - W / 2);
            d[1] = static_cast<float>(y - H / 2);
            d[3] = 1.0f;
        }
    filter(q);
    const double same = 1.0 + sigma; // neighbours closer than one tolerance unit: one surface
    const std::vector<float> r0 = rgb;
    parallel_for(
        H, o.threads,
        [&](long y0, long y1) {
            for (long y = y0; y < y1; ++y)
                for (int x = 0; x < W; ++x) {
                    const size_t i = static_cast<size_t>(y) * W + x;
                    const float* m = &q.v[4 * i];
                    if (work.sampled[i] || !(m[3] >= tau)) continue;
                    const double ox = m[0] / m[3] - (x - W / 2), oy = m[1] / m[3] - (y - H / 2);
                    const bool l = x > 0 && dx[i] <= same, r = x + 1 < W && dx[i + 1] <= same;
                    const bool u = y > 0 && dy[i] <= same, d = y + 1 < H && dy[i + W] <= same;
                    for (int k = 0; k < 3; ++k) {
                        const double c = r0[3 * i + k];
                        double gx = 0, gy = 0;
                        if (l && r) gx = 0.5 * (r0[3 * (i + 1) + k] - r0[3 * (i - 1) + k]);
                        else if (l) gx = c - r0[3 * (i - 1) + k];
                        else if (r) gx = r0[3 * (i + 1) + k] - c;
                        if (u && d) gy = 0.5 * (r0[3 * (i + W) + k] - r0[3 * (i - W) + k]);
                        else if (u) gy = c - r0[3 * (i - W) + k];
                        else if (d) gy = r0[3 * (i + W) + k] - c;
                        // Within the range of this pixel's and its used neighbours' estimates:
                        // beside a light, a steep slope times an offset would overshoot.
                        double lo = c, hi = c;
                        auto see = [&](bool use, size_t j) {
                            if (!use) return;
                            lo = std::min(lo, static_cast<double>(r0[3 * j + k]));
                            hi = std::max(hi, static_cast<double>(r0[3 * j + k]));
                        };
                        see(l, i - 1), see(r, i + 1), see(u, i - W), see(d, i + W);
                        // A correction as large as the value itself is no small slope but a
                        // neighbour across an unmarked edge: left alone.
                        const double delta = gx * ox + gy * oy;
                        if (std::fabs(delta) > kMaxCorrection * c) continue;
                        rgb[3 * i + k] = static_cast<float>(std::min(hi, std::max(lo, c - delta)));
                    }
                }
        },
        16);
}

// First-order normalized convolution (Westin, Knutsson and Westin's linear basis): where R0 is
// the samples' weighted mean, the weighted least-squares fit of a plane f(s) = R1 + g . (s - x)
// to the same samples with the same weights gives R1 = R0 - g . (m - x), m their weighted mean
// position and g the slope that their weighted covariance C and the covariance of positions
// and values give, g = (C + lambda I)^-1 cov(s, f). Ten moments (1, u, v, u^2, uv, v^2, f, u f,
// v f per channel) go through `filter` as four planes; positions are relative to the picture's
// centre (float: at 4096 pixels wide, C carries about 0.25 square pixels of rounding). lambda
// (square pixels) keeps the fit defined where the samples lie on a line (along an edge). A
// correction larger than a quarter of the value is not taken, as in first_order_correction.
// Only where the certainty is at least tau.
void linear_fit_correction(const Picture& work, double tau,
                           const std::function<void(Plane4&)>& filter, std::vector<float>& rgb,
                           int threads) {
    constexpr double kLambda = 0.1;
    const int W = work.width, H = work.height;
    Plane4 a(W, H), b(W, H), c(W, H), d(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = static_cast<size_t>(y) * W + x;
            if (!work.sampled[i]) continue;
            const float u = static_cast<float>(x - W / 2), v = static_cast<float>(y - H / 2);
            const float* s = &work.rgb[3 * i];
            const float f[3] = {std::max(0.0f, s[0]), std::max(0.0f, s[1]), std::max(0.0f, s[2])};
            float* pa = &a.v[4 * i];
            float* pb = &b.v[4 * i];
            float* pc = &c.v[4 * i];
            float* pd = &d.v[4 * i];
            pa[0] = 1.0f, pa[1] = u, pa[2] = v, pa[3] = u * u;
            pb[0] = u * v, pb[1] = v * v, pb[2] = f[0], pb[3] = f[1];
            pc[0] = f[2], pc[1] = u * f[0], pc[2] = u * f[1], pc[3] = u * f[2];
            pd[0] = v * f[0], pd[1] = v * f[1], pd[2] = v * f[2];
        }
    filter(a);
    filter(b);
    filter(c);
    filter(d);
    parallel_for(
        H, threads,
        [&](long y0, long y1) {
            for (long y = y0; y < y1; ++y)
                for (int x = 0; x < W; ++x) {
                    const size_t i = static_cast<size_t>(y) * W + x;
                    const float* pa = &a.v[4 * i];
                    const double m0 = pa[0];
                    if (work.sampled[i] || !(m0 >= tau)) continue;
                    const float* pb = &b.v[4 * i];
                    const float* pc = &c.v[4 * i];
                    const float* pd = &d.v[4 * i];
                    const double mx = pa[1] / m0, my = pa[2] / m0;
                    const double cxx = std::max(0.0, pa[3] / m0 - mx * mx) + kLambda,
                                 cxy = pb[0] / m0 - mx * my,
                                 cyy = std::max(0.0, pb[1] / m0 - my * my) + kLambda;
                    const double det = cxx * cyy - cxy * cxy;
                    if (!(det > 0.0)) continue;
                    const double ox = mx - (x - W / 2), oy = my - (static_cast<int>(y) - H / 2);
                    const double mf[3] = {pb[2] / m0, pb[3] / m0, pc[0] / m0};
                    const double uf[3] = {pc[1] / m0, pc[2] / m0, pc[3] / m0};
                    const double vf[3] = {pd[0] / m0, pd[1] / m0, pd[2] / m0};
                    for (int k = 0; k < 3; ++k) {
                        const double sx = uf[k] - mx * mf[k], sy = vf[k] - my * mf[k];
                        const double gx = (cyy * sx - cxy * sy) / det,
                                     gy = (cxx * sy - cxy * sx) / det;
                        const double r0 = rgb[3 * i + k], delta = gx * ox + gy * oy;
                        if (std::fabs(delta) > kMaxCorrection * r0) continue;
                        rgb[3 * i + k] = static_cast<float>(std::max(0.0, r0 - delta));
                    }
                }
        },
        16);
}

// OpenImageIO's push-pull of the samples (alpha 1) over the holes (alpha 0).
std::vector<float> push_pull(const Picture& p, int threads) {
    std::vector<float> rgba(4 * static_cast<size_t>(p.width) * p.height, 0.0f);
    for (size_t i = 0; i < p.sampled.size(); ++i) {
        if (!p.sampled[i]) continue;
        for (int k = 0; k < 3; ++k)
            rgba[4 * i + k] = std::max(0.0f, p.rgb[3 * i + k]);
        rgba[4 * i + 3] = 1.0f;
    }
    return fill_holes_push_pull(p.width, p.height, rgba, threads);
}

} // namespace

const char* method_name(Method m) {
    switch (m) {
    case Method::Plain:
        return "nc";
    case Method::VariableScale:
        return "vnc";
    case Method::EdgeAware:
        return "ea";
    case Method::PushPull:
        return "pp";
    case Method::DomainTransform:
        return "dt";
    case Method::DomainTransformLinear:
        return "dt1";
    }
    return "?";
}

Method parse_method(const std::string& name) {
    for (Method m : {Method::Plain, Method::VariableScale, Method::EdgeAware, Method::PushPull,
                     Method::DomainTransform, Method::DomainTransformLinear})
        if (name == method_name(m)) return m;
    throw user_error("unknown method \"" + name + "\" (nc, vnc, ea, pp, dt or dt1)");
}

double mean_spacing(size_t pixels, size_t samples) {
    if (samples == 0) return std::sqrt(static_cast<double>(pixels));
    return std::sqrt(static_cast<double>(pixels) / static_cast<double>(samples));
}

void add_edge_map(GBuffer& g, const std::string& path) {
    Guide e = read_guide(path); // its errors name the file
    if (g.width == 0 && g.height == 0) {
        g.width = e.width;
        g.height = e.height;
    } else if (e.width != g.width || e.height != g.height) {
        throw user_error(path + ": edge map size " + std::to_string(e.width) + "x" +
                         std::to_string(e.height) + " does not match the G-buffer's " +
                         std::to_string(g.width) + "x" + std::to_string(g.height));
    }
    g.edges = std::move(e.v);
}

Picture reconstruct(const Picture& sparse, const NconvOptions& o, const GBuffer* gbuffer,
                    NconvReport* report) {
    const int W = sparse.width, H = sparse.height;
    const size_t n = static_cast<size_t>(W) * H;
    if (sparse.sampled.size() != n) throw user_error("not a sparse sample picture");
    size_t count = 0;
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max()};
    float hi[3] = {0.0f, 0.0f, 0.0f};
    for (size_t i = 0; i < n; ++i) {
        if (!sparse.sampled[i]) continue;
        ++count;
        for (int k = 0; k < 3; ++k) {
            float v = std::max(0.0f, sparse.rgb[3 * i + k]);
            lo[k] = std::min(lo[k], v);
            hi[k] = std::max(hi[k], v);
        }
    }
    if (count == 0) throw user_error("no samples in the picture");
    if (o.method == Method::EdgeAware || o.method == Method::DomainTransform ||
        o.method == Method::DomainTransformLinear) {
        if (!gbuffer)
            throw user_error(o.method == Method::EdgeAware
                                 ? "the edge-aware method needs a G-buffer"
                                 : "the domain-transform method needs an edge map or a G-buffer");
        if (gbuffer->width != W || gbuffer->height != H)
            throw user_error("G-buffer size " + std::to_string(gbuffer->width) + "x" +
                             std::to_string(gbuffer->height) + " does not match the picture's " +
                             std::to_string(W) + "x" + std::to_string(H));
    }

    // Optional compressive domain (see NconvOptions::log_domain).
    Picture work_copy;
    const Picture* work = &sparse;
    double scale = 1.0;
    if (o.log_domain) {
        std::vector<float> lum;
        lum.reserve(count);
        for (size_t i = 0; i < n; ++i)
            if (sparse.sampled[i]) {
                const float* c = &sparse.rgb[3 * i];
                lum.push_back(0.2126f * std::max(0.0f, c[0]) + 0.7152f * std::max(0.0f, c[1]) +
                              0.0722f * std::max(0.0f, c[2]));
            }
        std::nth_element(lum.begin(), lum.begin() + lum.size() / 2, lum.end());
        scale = lum[lum.size() / 2];
        if (!(scale > 0.0)) scale = *std::max_element(lum.begin(), lum.end());
        if (!(scale > 0.0)) scale = 1.0;
        work_copy = sparse;
        for (size_t i = 0; i < n; ++i)
            if (sparse.sampled[i])
                for (int k = 0; k < 3; ++k)
                    work_copy.rgb[3 * i + k] = static_cast<float>(
                        std::log1p(std::max(0.0f, sparse.rgb[3 * i + k]) / scale));
        work = &work_copy;
    }

    const double sigma = o.sigma > 0.0 ? o.sigma : o.density_scale * mean_spacing(n, count);
    NconvReport rep;
    rep.samples = count;
    rep.sigma = sigma;
    rep.levels = 1;
    std::vector<float> rgb;
    if (count == n) {
        rgb = sparse.rgb; // every pixel is a sample: nothing to reconstruct
    } else if (o.method == Method::PushPull) {
        rgb = push_pull(*work, thread_count(o.threads));
    } else if (o.method == Method::DomainTransform || o.method == Method::DomainTransformLinear) {
        std::vector<double> dx, dy;
        guide_distances(*gbuffer, o, sigma, dx, dy);
        const double tau = o.min_certainty * recursive_filter_peak(sigma, o.dt_iterations);
        Plane4 p = certainty_planes(*work);
        recursive_filter(p, dx, dy, sigma, o.dt_iterations, o.threads);
        // An edge pixel that is not a sample (the quadtree's -En 2 and up) lies in the band of
        // edge pixels that straddles the edge, on neither side of it: it takes the edge-ignoring
        // variable-scale fill of the samples around it, as does a pixel no sample reaches
        // inside its edges.
        std::vector<uint8_t> band(n, 0);
        bool any_band = false;
        if (!gbuffer->edges.empty())
            for (size_t i = 0; i < n; ++i)
                if (!work->sampled[i] && gbuffer->edges[i] > o.edge_threshold)
                    band[i] = 1, any_band = true;
        rgb.assign(3 * n, 0.0f);
        std::vector<float> fill;
        if (any_band || min_certainty(p) < tau) {
            fill = pyramid_nc(*work, o.vs_sigma, o.vs_samples, o.threads, &rep.levels);
            rgb = fill;
        }
        blend_level(p, tau, rgb);
        const auto filter = [&](Plane4& q) {
            recursive_filter(q, dx, dy, sigma, o.dt_iterations, o.threads);
        };
        if (o.method == Method::DomainTransformLinear)
            linear_fit_correction(*work, tau, filter, rgb, o.threads);
        else if (o.first_order)
            first_order_correction(*work, dx, dy, sigma, tau, o, filter, rgb);
        for (size_t i = 0; i < n; ++i)
            if (band[i])
                for (int k = 0; k < 3; ++k)
                    rgb[3 * i + k] = fill[3 * i + k];
    } else if (o.method == Method::VariableScale) {
        rep.sigma = o.sigma > 0.0 ? o.sigma : o.vs_sigma;
        rgb = pyramid_nc(*work, rep.sigma, o.vs_samples, o.threads, &rep.levels);
    } else {
        const double tau = o.min_certainty * cascade_peak(box_widths(sigma));
        if (o.method == Method::Plain) {
            rgb = pyramid_nc(*work, sigma, tau, o.threads, &rep.levels);
        } else {
            std::vector<double> dx, dy;
            guide_distances(*gbuffer, o, sigma, dx, dy);
            Plane4 p = certainty_planes(*work);
            domain_transform_blur(p, dx, dy, sigma, o.dt_iterations, o.threads);
            rgb.assign(3 * n, 0.0f);
            bool fallback = min_certainty(p) < tau;
            if (fallback) // regions no sample reaches inside their edges: variable scale there
                rgb = pyramid_nc(*work, o.vs_sigma, o.vs_samples, o.threads, &rep.levels);
            blend_level(p, tau, rgb);
            if (o.first_order)
                first_order_correction(*work, dx, dy, sigma, tau, o,
                                       [&](Plane4& q) {
                                           domain_transform_blur(q, dx, dy, sigma,
                                                                 o.dt_iterations, o.threads);
                                       },
                                       rgb);
        }
    }

    if (o.log_domain && count != n)
        for (float& v : rgb)
            v = static_cast<float>(scale * std::expm1(static_cast<double>(v)));

    Picture out;
    out.width = W;
    out.height = H;
    out.rows_read = H;
    out.header = sparse.header;
    // The result is a full picture: SAMPLED_PIXELS= no longer describes it.
    auto& lines = out.header.lines;
    lines.erase(
        std::remove_if(lines.begin(), lines.end(),
                       [](const std::string& l) { return l.rfind("SAMPLED_PIXELS=", 0) == 0; }),
        lines.end());
    out.rgb = std::move(rgb);
    for (size_t i = 0; i < n; ++i) {
        float* d = &out.rgb[3 * i];
        if (sparse.sampled[i]) {
            for (int k = 0; k < 3; ++k)
                d[k] = sparse.rgb[3 * i + k];
            continue;
        }
        // Convex combinations stay in the samples' range; the clamp only guards rounding.
        for (int k = 0; k < 3; ++k) {
            float v = d[k];
            if (!std::isfinite(v)) v = lo[k];
            d[k] = std::min(hi[k], std::max(lo[k], v));
        }
    }
    if (report) *report = rep;
    return out;
}

} // namespace rt::recon
