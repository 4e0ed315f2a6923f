// geometry.cpp: exact double-precision intersection for Radiance's surface types and mesh
// triangles, and the BVH's traversal (its build: bvh_build.cpp).
#include "rtrace_core/geometry.h"

#include "rtrace_core/instance.h"

#include <algorithm>
#include <cstring>

namespace rt {

void surface_bounds(const Surface& s, Vec3& lo, Vec3& hi) {
    lo = Vec3(kHuge, kHuge, kHuge);
    hi = -lo;
    switch (s.type) {
    case SurfType::Polygon:
        for (auto& v : s.verts)
            grow_box(lo, hi, v);
        break;
    case SurfType::Sphere:
    case SurfType::Bubble:
        lo = s.p0 - Vec3(s.r0, s.r0, s.r0);
        hi = s.p0 + Vec3(s.r0, s.r0, s.r0);
        break;
    case SurfType::Ring: {
        // Extent of a disk of radius r1 with normal n along axis i is r1*sqrt(1-n_i^2).
        Vec3 e;
        for (int i = 0; i < 3; ++i)
            e[i] = s.r1 * std::sqrt(std::max(0.0, 1 - s.normal[i] * s.normal[i]));
        lo = s.p0 - e;
        hi = s.p0 + e;
        break;
    }
    case SurfType::Source:
        break;
    default: {
        Vec3 a = normalized(s.p1 - s.p0);
        Vec3 e0, e1;
        for (int i = 0; i < 3; ++i) {
            double k = std::sqrt(std::max(0.0, 1 - a[i] * a[i]));
            e0[i] = s.r0 * k;
            e1[i] = s.r1 * k;
        }
        lo = vmin(s.p0 - e0, s.p1 - e1);
        hi = vmax(s.p0 + e0, s.p1 + e1);
    }
    }
    // Pad by a relative epsilon so flat boxes still have volume for the slab test.
    Vec3 pad;
    for (int i = 0; i < 3; ++i)
        pad[i] = 1e-9 * (std::fabs(lo[i]) + std::fabs(hi[i])) + 1e-12;
    lo -= pad;
    hi += pad;
}

namespace {

// Relative epsilon for re-hitting a curved surface the ray starts on.
inline double rel_eps(const Vec3& org, double scale) {
    return 1e-9 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) + scale);
}

bool inside_polygon(const PolyData& pd, const Surface& s, const Vec3& p) {
    double px = p[pd.ax0] - s.verts[0][pd.ax0];
    double py = p[pd.ax1] - s.verts[0][pd.ax1];
    bool in = false;
    size_t n = pd.u.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        double yi = pd.v[i], yj = pd.v[j];
        if ((yi > py) != (yj > py)) {
            double x = pd.u[j] + (py - yj) * (pd.u[i] - pd.u[j]) / (yi - yj);
            if (px < x) in = !in;
        }
    }
    return in;
}

} // namespace

bool Bvh::hit_triangle(int id, const Vec3& org, const Vec3& dir, double tmin, double tmax,
                       Hit& h) const {
    // The polygon's test (below) on a face's record: the same arithmetic, so a mesh face and the
    // same triangle as a polygon are hit alike.
    const MeshTriangle& tr = mesh_->tris[id];
    double dn = dot(tr.normal, dir);
    if (dn == 0) return false;
    double t = dot(tr.normal, tr.base - org) / dn;
    if (!(t > std::max(tmin,
                       1e-12 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) + 1e-3)) &&
          t < tmax))
        return false;
    Vec3 p = org + dir * t;
    const Vec3& v0 = mesh_->verts[tr.v[0]];
    double px = p[tr.ax0] - v0[tr.ax0], py = p[tr.ax1] - v0[tr.ax1];
    double u[3], v[3];
    for (int i = 0; i < 3; ++i) {
        const Vec3& w = mesh_->verts[tr.v[i]];
        u[i] = w[tr.ax0] - v0[tr.ax0];
        v[i] = w[tr.ax1] - v0[tr.ax1];
    }
    bool in = false;
    for (int i = 0, j = 2; i < 3; j = i++)
        if ((v[i] > py) != (v[j] > py)) {
            double x = u[j] + (py - v[j]) * (u[i] - u[j]) / (v[i] - v[j]);
            if (px < x) in = !in;
        }
    if (!in) return false;
    h.t = t;
    h.surf = id;
    h.point = p;
    h.normal = tr.normal;
    return true;
}

bool Bvh::hit_surface(int id, const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                      Hit& h) const {
    if (mesh_) return hit_triangle(id, org, dir, tmin, tmax, h);
    if (id >= static_cast<int>(scene_->surfaces.size())) {
        const Instance& in = *scene_->instances[id - scene_->surfaces.size()];
        if (!in.intersect(org, dir, tmin, tmax, id == skip, h)) return false;
        h.surf = id;
        return true;
    }
    const Surface& s = scene_->surfaces[id];
    switch (s.type) {
    case SurfType::Polygon:
    case SurfType::Ring: {
        if (id == skip) return false;
        double dn = dot(s.normal, dir);
        if (dn == 0) return false;
        // Distance from the plane measured from a point on it keeps precision far from the origin.
        const Vec3& base = s.type == SurfType::Polygon ? poly_[id].base : s.p0;
        double t = dot(s.normal, base - org) / dn;
        // A coincident copy of the surface the ray leaves is not hit again (relative epsilon).
        if (!(t > std::max(tmin, 1e-12 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) +
                                          1e-3)) &&
              t < tmax))
            return false;
        Vec3 p = org + dir * t;
        if (s.type == SurfType::Polygon) {
            if (!inside_polygon(poly_[id], s, p)) return false;
        } else {
            double r2 = length2(p - s.p0);
            if (r2 > s.r1 * s.r1 || r2 < s.r0 * s.r0) return false;
        }
        h.t = t;
        h.surf = id;
        h.point = p;
        h.normal = s.normal;
        return true;
    }
    case SurfType::Sphere:
    case SurfType::Bubble: {
        Vec3 oc = org - s.p0;
        double b = dot(oc, dir);
        double c = dot(oc, oc) - s.r0 * s.r0;
        double disc = b * b - c;
        if (disc < 0) return false;
        double sq = std::sqrt(disc);
        // Numerically stable roots.
        double q = b > 0 ? -b - sq : -b + sq;
        double t0 = q, t1 = q != 0 ? c / q : -b;
        if (t0 > t1) std::swap(t0, t1);
        double eps = std::max(tmin, id == skip ? rel_eps(org, s.r0) + 1e-7 * s.r0 : tmin);
        double t = t0 > eps ? t0 : t1;
        if (!(t > eps && t < tmax)) return false;
        h.t = t;
        h.surf = id;
        h.point = org + dir * t;
        h.normal = (h.point - s.p0) / s.r0;
        normalize(h.normal);
        if (s.type == SurfType::Bubble) h.normal = -h.normal;
        return true;
    }
    case SurfType::Cone:
    case SurfType::Cup:
    case SurfType::Cylinder:
    case SurfType::Tube: {
        Vec3 axis = s.p1 - s.p0;
        double len = normalize(axis);
        double k = (s.r1 - s.r0) / len;
        Vec3 q = org - s.p0;
        double qz = dot(q, axis), dz = dot(dir, axis);
        Vec3 qp = q - axis * qz, dp = dir - axis * dz;
        // |qp + t dp|^2 = (r0 + k (qz + t dz))^2
        double rq = s.r0 + k * qz;
        double A = dot(dp, dp) - k * k * dz * dz;
        double B = dot(qp, dp) - k * rq * dz;
        double C = dot(qp, qp) - rq * rq;
        double roots[2];
        int nr = 0;
        if (std::fabs(A) < 1e-15) {
            if (B == 0) return false;
            roots[nr++] = -C / (2 * B);
        } else {
            double disc = B * B - A * C;
            if (disc < 0) return false;
            double sq = std::sqrt(disc);
            double qq = B > 0 ? -B - sq : -B + sq;
            roots[nr++] = qq / A;
            if (qq != 0) roots[nr++] = C / qq;
            if (nr == 2 && roots[0] > roots[1]) std::swap(roots[0], roots[1]);
        }
        double scale = std::max(s.r0, s.r1);
        double eps = std::max(tmin, id == skip ? rel_eps(org, scale) + 1e-7 * scale : tmin);
        for (int i = 0; i < nr; ++i) {
            double t = roots[i];
            if (!(t > eps && t < tmax)) continue;
            double z = qz + t * dz;
            if (z < 0 || z > len) continue;
            double rz = s.r0 + k * z;
            if (rz < 0) continue;
            Vec3 rp = qp + dp * t;
            double rl = length(rp);
            if (rl == 0) continue;
            Vec3 n = rp / rl - axis * k;
            normalize(n);
            if (s.inward()) n = -n;
            h.t = t;
            h.surf = id;
            h.point = org + dir * t;
            h.normal = n;
            return true;
        }
        return false;
    }
    case SurfType::Source:
        return false;
    }
    return false;
}

double Bvh::tie_limit(int best_id, int id, double best) const {
    // Stock tests an instance before the surfaces beside it and keeps the first of equal hits, so
    // an instance wins a (near) tie with a plain surface, whichever comes first here.
    const int ns = static_cast<int>(scene_->surfaces.size());
    if (best_id < 0 || (best_id >= ns) == (id >= ns)) return best;
    return id >= ns ? best * (1 + 1e-12) : best * (1 - 1e-12);
}

bool Bvh::intersect(const Vec3& org, const Vec3& dir, double tmax, int skip, Hit& hit) const {
    return intersect(org, dir, 0.0, tmax, skip, hit);
}

bool Bvh::intersect(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                    Hit& hit) const {
    if (nodes_.empty()) return false;
    hit.surf = -1;
    double best = tmax > 0 ? tmax : kHuge;
    Vec3 inv(1.0 / dir.x, 1.0 / dir.y, 1.0 / dir.z);
    int stack[128];
    int sp = 0;
    stack[sp++] = 0;
    while (sp) {
        const Node& nd = nodes_[stack[--sp]];
        double t0 = tmin, t1 = best;
        bool miss = false;
        for (int a = 0; a < 3 && !miss; ++a) {
            double ta = (nd.lo[a] - org[a]) * inv[a];
            double tb = (nd.hi[a] - org[a]) * inv[a];
            if (ta > tb) std::swap(ta, tb);
            if (std::isnan(ta)) ta = -kHuge;
            if (std::isnan(tb)) tb = kHuge;
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            miss = t0 > t1;
        }
        if (miss) continue;
        int idx = static_cast<int>(&nd - nodes_.data());
        if (nd.count > 0) {
            for (int i = nd.first; i < nd.first + nd.count; ++i) {
                Hit h;
                if (hit_surface(prims_[i], org, dir, tmin, tie_limit(hit.surf, prims_[i], best),
                                skip, h)) {
                    best = h.t;
                    hit = h;
                }
            }
        } else {
            // Visit the nearer child first.
            int left = idx + 1, right = nd.first;
            const Node& l = nodes_[left];
            const Node& r = nodes_[right];
            Vec3 lc = (l.lo + l.hi) * 0.5, rc = (r.lo + r.hi) * 0.5;
            bool left_first = dot(lc - rc, dir) < 0;
            if (sp + 2 > 128) continue;
            if (left_first) {
                stack[sp++] = right;
                stack[sp++] = left;
            } else {
                stack[sp++] = left;
                stack[sp++] = right;
            }
        }
    }
    return hit.surf >= 0;
}

} // namespace rt
