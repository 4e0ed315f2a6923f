// pattern_mean.cpp: patterns at their mean colour in the preview.
#include "snapshot/pattern_mean.h"

#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"

#include <cmath>
#include <vector>

namespace rt {
namespace snap {
namespace {

constexpr int kGrid = 5; // kGrid x kGrid points, at cell centres

struct Sample {
    Vec3 p, n;
};

// Points and outward normals spread over the surface.
std::vector<Sample> samples(const Surface& s) {
    std::vector<Sample> out;
    for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j) {
            const double a = (i + 0.5) / kGrid, b = (j + 0.5) / kGrid;
            switch (s.type) {
            case SurfType::Polygon: { // a fan from the first vertex: a point in each triangle
                const size_t k = 1 + (static_cast<size_t>(i * kGrid + j) % (s.verts.size() - 2));
                const double u = a * (1 - 0.5 * b), v = 0.5 * a * b; // inside the triangle
                out.push_back({s.verts[0] + (s.verts[k] - s.verts[0]) * u +
                                   (s.verts[k + 1] - s.verts[0]) * v,
                               s.normal});
                break;
            }
            case SurfType::Sphere:
            case SurfType::Bubble: {
                const double z = 1 - 2 * a, r = std::sqrt(std::max(0.0, 1 - z * z)),
                             ph = 2 * kPi * b;
                const Vec3 n(r * std::cos(ph), r * std::sin(ph), z);
                out.push_back({s.p0 + n * s.r0, n});
                break;
            }
            case SurfType::Ring: {
                const Vec3 u = perpendicular(s.normal), w = cross(s.normal, u);
                const double r = s.r0 + (s.r1 - s.r0) * a, ph = 2 * kPi * b;
                out.push_back({s.p0 + (u * std::cos(ph) + w * std::sin(ph)) * r, s.normal});
                break;
            }
            case SurfType::Source:
                return out;
            default: { // cones, cups, cylinders, tubes
                Vec3 ax = s.p1 - s.p0;
                normalize(ax);
                const Vec3 u = perpendicular(ax), w = cross(ax, u);
                const double ph = 2 * kPi * b, r = s.r0 + (s.r1 - s.r0) * a;
                const Vec3 radial = u * std::cos(ph) + w * std::sin(ph);
                out.push_back({s.p0 + (s.p1 - s.p0) * a + radial * r, radial});
                break;
            }
            }
        }
    return out;
}

} // namespace

Color pattern_mean(const Scene& scene, const Surface& s) {
    if (!s.mat || !s.mat->pattern || !scene.patterns) return Color(1, 1, 1);
    Color sum;
    int n = 0;
    for (const Sample& p : samples(s)) {
        PatternHit h;
        h.point = p.p;
        h.normal = p.n;
        h.dir = -p.n;
        h.rdot = 1;
        h.dist = h.shadow_dist = 1;
        try {
            sum += scene.patterns->color(s.mat->pattern, h);
            ++n;
        } catch (const Error&) { // an error met while rendering: the render will say it
            return Color(1, 1, 1);
        }
    }
    if (n == 0) return Color(1, 1, 1);
    Color c = sum * (1.0 / n);
    for (int k = 0; k < 3; ++k)
        if (!(c[k] >= 0) || !std::isfinite(c[k])) c[k] = 0;
    return c;
}

} // namespace snap
} // namespace rt
