// source_drawing.cpp: small light sources painted into the sampled picture (rpict's
// SmallSourceDrawing). Each source's image is a convex polygon: the corners of its sampling frame
// (a flat source's outline, a square of a distant source's solid angle, the box about a sphere or a
// cylinder) projected by the view. A source narrower than the -ps spacing is drawn pixel by pixel.
#include "rtrace_core/source_drawing.h"

#include "rtrace_core/frame.h"
#include "rtrace_core/rng.h"

#include <algorithm>
#include <cmath>

namespace rt {

ImagePolygon clip_to_box(const ImagePolygon& p, double x0, double x1, double y0, double y1) {
    // Sutherland-Hodgman against each side: keep where side(q) >= 0.
    ImagePolygon cur = p, next;
    for (int k = 0; k < 4 && !cur.empty(); ++k) {
        const int axis = k / 2;
        const double lim = k == 0 ? x0 : k == 1 ? x1 : k == 2 ? y0 : y1;
        const double sgn = k % 2 == 0 ? 1.0 : -1.0;
        auto side = [&](const std::array<double, 2>& q) { return sgn * (q[axis] - lim); };
        next.clear();
        for (size_t i = 0; i < cur.size(); ++i) {
            const auto& a = cur[i];
            const auto& b = cur[(i + 1) % cur.size()];
            const double sa = side(a), sb = side(b);
            if (sa >= 0) next.push_back(a);
            if ((sa >= 0) != (sb >= 0)) {
                const double t = sa / (sa - sb);
                next.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
            }
        }
        cur.swap(next);
    }
    if (cur.size() < 3) cur.clear();
    return cur;
}

ImagePolygon convex_hull(ImagePolygon pts) {
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a,
                    const std::array<double, 2>& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    ImagePolygon h(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) { // lower chain
        while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, lo = k + 1; i-- > 0;) { // upper chain
        while (k >= lo && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    return h;
}

double polygon_area(const ImagePolygon& p) {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        const auto& u = p[i];
        const auto& v = p[(i + 1) % p.size()];
        a += u[0] * v[1] - u[1] * v[0];
    }
    return 0.5 * std::fabs(a);
}

double min_width2(const ImagePolygon& p, double aspect2) {
    // For each edge, the farthest vertex from its line; the least of those is the width.
    const double sy = std::sqrt(aspect2);
    double best = HUGE_VAL;
    for (size_t i = 0; i < p.size(); ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % p.size()];
        const double ex = b[0] - a[0], ey = (b[1] - a[1]) * sy;
        const double len2 = ex * ex + ey * ey;
        if (len2 <= 0) continue;
        double far2 = 0;
        for (const auto& q : p) {
            const double c = ex * (q[1] - a[1]) * sy - ey * (q[0] - a[0]);
            far2 = std::max(far2, c * c / len2);
        }
        best = std::min(best, far2);
    }
    return best;
}

bool SourceDrawing::image_polygon(const LightSource& s, ImagePolygon& out) const {
    std::vector<Vec3> corners;
    auto box = [&](const Vec3& c, const Vec3& u, const Vec3& v, const Vec3& w) {
        for (int k = 0; k < 8; ++k)
            corners.push_back(c + u * (k & 1 ? 1 : -1) + v * (k & 2 ? 1 : -1) + w * (k & 4 ? 1 : -1));
    };
    if (s.flags & LightSource::kDistant) {
        if (std::sqrt(s.ss2 / kPi) >= 0.05) return false; // large: sampling finds it
        // A square of the source's solid angle about its direction, at unit distance.
        const Vec3 u = perpendicular(s.loc) * (0.5 * std::sqrt(s.ss2));
        const Vec3 v = cross(s.loc, u);
        for (int k = 0; k < 4; ++k) {
            const Vec3 d = s.loc + u * (k == 1 || k == 2 ? 1 : -1) + v * (k >= 2 ? 1 : -1);
            corners.push_back(view_.vp + d * (1 + view_.vfore));
        }
    } else if (s.flags & LightSource::kFlat) {
        if (dot(s.loc - view_.vp, s.normal) >= 0) return false; // faces away
        if (s.flags & LightSource::kClip) { // the outline itself
            for (size_t i = 0; i < s.poly_u.size(); ++i)
                corners.push_back(s.loc + s.su * s.poly_u[i] + s.sv * s.poly_v[i]);
        } else if (s.flags & LightSource::kCircle) { // a square of the disk's area
            const Vec3 u = normalized(s.su) * (0.5 * std::sqrt(s.ss2));
            const Vec3 v = cross(s.normal, u);
            for (int k = 0; k < 4; ++k)
                corners.push_back(s.loc + u * (k == 1 || k == 2 ? 1 : -1) + v * (k >= 2 ? 1 : -1));
        } else {
            for (int k = 0; k < 4; ++k)
                corners.push_back(s.loc + s.su * (k == 1 || k == 2 ? 1 : -1) +
                                  s.sv * (k >= 2 ? 1 : -1));
        }
    } else if (s.flags & LightSource::kCylinder) {
        const Vec3 axis = normalized(s.su);
        const Vec3 w = perpendicular(axis) * (0.8559 * s.radius);
        box(s.loc, s.su, cross(w, axis), w);
    } else { // a sphere: the box stock samples it by
        const double a = 0.7236 * s.radius;
        box(s.loc, Vec3(a, 0, 0), Vec3(0, a, 0), Vec3(0, 0, a));
    }
    ImagePolygon pts;
    for (const Vec3& c : corners) {
        double x, y, depth;
        if (!view_.project(c, x, y, depth)) return false; // partly behind the view
        pts.push_back({x, y});
    }
    out = convex_hull(pts);
    return out.size() >= 3;
}

SourceDrawing::SourceDrawing(const Renderer& ren, const View& view, int xres, int yres,
                             uint64_t seed, const std::function<int(int, int, int, int)>& spacing_at)
    : ren_(ren), view_(view), xres_(xres), yres_(yres), seed_(seed) {
    if (!ren.options().dv || view.type == 'l' || xres <= 0 || yres <= 0) return;
    const auto& srcs = ren.sources();
    const double aspect2 = view.vn * view.vn / (view.hn * view.hn);
    for (size_t i = 0; i < srcs.size(); ++i) {
        const LightSource& s = srcs[i];
        if (s.mat && s.mat->type == MatType::Illum) continue;
        ImagePolygon p;
        if (!image_polygon(s, p)) continue;
        p = clip_to_box(p, 0, 1, 0, 1);
        if (p.size() < 3) continue;
        Entry e{static_cast<int>(i), p, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
        for (const auto& q : p) {
            e.xmin = std::min(e.xmin, q[0]);
            e.xmax = std::max(e.xmax, q[0]);
            e.ymin = std::min(e.ymin, q[1]);
            e.ymax = std::max(e.ymax, q[1]);
        }
        const int xa = static_cast<int>(std::floor(e.xmin * xres));
        const int xb = std::max(xa + 1, static_cast<int>(std::ceil(e.xmax * xres)));
        const int ra = yres - std::max(1, static_cast<int>(std::ceil(e.ymax * yres)));
        const int rb = std::max(ra + 1, yres - static_cast<int>(std::floor(e.ymin * yres)));
        const double spacing = spacing_at(xa, ra, xb, rb) / static_cast<double>(xres);
        if (min_width2(p, aspect2) > spacing * spacing) continue; // sampling sees it
        polys_.push_back(std::move(e));
    }
}

void SourceDrawing::draw(int r0, int r1, int x0, int x1, float* rgb) const {
    const int W = x1 - x0;
    for (const Entry& e : polys_) {
        const LightSource& s = ren_.sources()[static_cast<size_t>(e.src)];
        // Pixel rows (from the bottom) and columns the polygon's box touches, within the block.
        const int ya = std::max(yres_ - 1 - r1, static_cast<int>(std::floor(e.ymin * yres_)));
        const int yb = std::min(yres_ - 1 - r0, static_cast<int>(std::ceil(e.ymax * yres_)) - 1);
        const int xa = std::max(x0, static_cast<int>(std::floor(e.xmin * xres_)));
        const int xb = std::min(x1 - 1, static_cast<int>(std::ceil(e.xmax * xres_)) - 1);
        for (int y = ya; y <= yb; ++y)
            for (int x = xa; x <= xb; ++x) {
                const ImagePolygon part =
                    clip_to_box(e.poly, static_cast<double>(x) / xres_, (x + 1.0) / xres_,
                                static_cast<double>(y) / yres_, (y + 1.0) / yres_);
                if (part.empty()) continue;
                double cx = 0, cy = 0;
                for (const auto& q : part) {
                    cx += q[0];
                    cy += q[1];
                }
                cx /= static_cast<double>(part.size());
                cy /= static_cast<double>(part.size());
                Vec3 org, dir;
                const double tmax = view_.ray(cx, cy, org, dir);
                if (tmax < -kFtiny) continue; // outside the view
                if ((s.flags & LightSource::kSpot) && dot(-dir, s.aim) < s.spot_cos) continue;
                Rng rng(pixel_seed(x, y, seed_) ^ (0x9E3779B97F4A7C15ull * (e.src + 1)));
                Ray r = ren_.primary(org, dir, tmax, &rng);
                r.rtype = r.crtype = kShadow;
                r.src = e.src;
                ren_.trace(r);
                if (!(intens(r.col) > kFtiny) || !std::isfinite(intens(r.col)))
                    continue; // missed, or blocked
                ren_.stats().primary_hit.store(true, std::memory_order_relaxed); // not black
                const double w = polygon_area(part) * xres_ * yres_;
                float* p = rgb + 3 * (static_cast<size_t>(yres_ - 1 - y - r0) * W + (x - x0));
                const float c[3] = {static_cast<float>(r.col.r), static_cast<float>(r.col.g),
                                    static_cast<float>(r.col.b)};
                if (!bigdiff(c, p, 0.07)) { // the pixel's own ray found the source
                    for (int k = 0; k < 3; ++k)
                        p[k] = static_cast<float>(p[k] * w);
                    continue;
                }
                for (int k = 0; k < 3; ++k)
                    p[k] = static_cast<float>(w * c[k] + (1 - w) * p[k]);
            }
    }
}

} // namespace rt
