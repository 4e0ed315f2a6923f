// geometry.cpp: exact double-precision intersection for Radiance's surface types and a binned-SAH
// BVH.
#include "rtrace_core/geometry.h"

#include "rtrace_core/instance.h"

#include <algorithm>
#include <cmath>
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

void Bvh::build(const Scene& scene) {
    scene_ = &scene;
    nodes_.clear();
    prims_.clear();
    poly_.assign(scene.surfaces.size(), PolyData());
    std::vector<int> ids;
    const size_t nprim = scene.surfaces.size() + scene.instances.size();
    std::vector<Vec3> lo(nprim), hi(nprim), c(nprim);
    for (size_t k = 0; k < scene.instances.size(); ++k) { // instances follow the surfaces
        const Instance& in = *scene.instances[k];
        if (in.lo.x > in.hi.x) continue; // nothing in it
        int id = static_cast<int>(scene.surfaces.size() + k);
        ids.push_back(id);
        lo[id] = in.lo;
        hi[id] = in.hi;
        c[id] = (in.lo + in.hi) * 0.5;
    }
    for (const auto& s : scene.surfaces) {
        if (s.type == SurfType::Source) continue;
        ids.push_back(s.index);
        surface_bounds(s, lo[s.index], hi[s.index]);
        c[s.index] = (lo[s.index] + hi[s.index]) * 0.5;
        if (s.type == SurfType::Polygon) {
            PolyData& pd = poly_[s.index];
            int ax = 0;
            for (int i = 1; i < 3; ++i)
                if (std::fabs(s.normal[i]) > std::fabs(s.normal[ax])) ax = i;
            pd.ax0 = (ax + 1) % 3;
            pd.ax1 = (ax + 2) % 3;
            // A slightly non-planar polygon is intersected in its mean plane (Newell normal through
            // the vertex average), as stock Radiance does, measured from near the first vertex.
            pd.base = s.verts[0] - s.normal * (dot(s.normal, s.verts[0]) - s.offset);
            for (auto& v : s.verts) {
                pd.u.push_back(v[pd.ax0] - s.verts[0][pd.ax0]);
                pd.v.push_back(v[pd.ax1] - s.verts[0][pd.ax1]);
            }
        }
    }
    if (ids.empty()) return;
    nodes_.reserve(2 * ids.size());
    build_node(ids, lo, hi, c, 0, static_cast<int>(ids.size()));
    prims_ = ids;
}

int Bvh::build_node(std::vector<int>& ids, std::vector<Vec3>& lo, std::vector<Vec3>& hi,
                    std::vector<Vec3>& c, int begin, int end) {
    int me = static_cast<int>(nodes_.size());
    nodes_.push_back(Node());
    Vec3 blo(kHuge, kHuge, kHuge), bhi = -blo, clo = blo, chi = bhi;
    for (int i = begin; i < end; ++i) {
        blo = vmin(blo, lo[ids[i]]);
        bhi = vmax(bhi, hi[ids[i]]);
        clo = vmin(clo, c[ids[i]]);
        chi = vmax(chi, c[ids[i]]);
    }
    for (int a = 0; a < 3; ++a) { // outward, so a float box holds its double one
        float l = static_cast<float>(blo[a]), h = static_cast<float>(bhi[a]);
        if (static_cast<double>(l) > blo[a]) l = std::nextafter(l, -HUGE_VALF);
        if (static_cast<double>(h) < bhi[a]) h = std::nextafter(h, HUGE_VALF);
        nodes_[me].b[0][a] = l;
        nodes_[me].b[1][a] = h;
    }
    int n = end - begin;
    auto area = [](const Vec3& l, const Vec3& h) {
        Vec3 d = h - l;
        return d.x * d.y + d.y * d.z + d.z * d.x;
    };
    if (n <= 2) {
        nodes_[me].first = begin;
        nodes_[me].count = n;
        return me;
    }
    // Binned SAH over the axis of largest centroid extent.
    constexpr int kBins = 16;
    int best_axis = -1, best_split = -1;
    double best_cost = n * area(blo, bhi);
    for (int axis = 0; axis < 3; ++axis) {
        double ext = chi[axis] - clo[axis];
        if (ext <= 0) continue;
        struct Bin {
            Vec3 lo{kHuge, kHuge, kHuge}, hi{-kHuge, -kHuge, -kHuge};
            int n = 0;
        } bins[kBins];
        for (int i = begin; i < end; ++i) {
            int b =
                std::min(kBins - 1, static_cast<int>(kBins * (c[ids[i]][axis] - clo[axis]) / ext));
            bins[b].lo = vmin(bins[b].lo, lo[ids[i]]);
            bins[b].hi = vmax(bins[b].hi, hi[ids[i]]);
            bins[b].n++;
        }
        double right_area[kBins];
        int right_n[kBins];
        Vec3 rl(kHuge, kHuge, kHuge), rh = -rl;
        int rn = 0;
        for (int b = kBins - 1; b > 0; --b) {
            rl = vmin(rl, bins[b].lo);
            rh = vmax(rh, bins[b].hi);
            rn += bins[b].n;
            right_area[b] = rn ? area(rl, rh) : 0;
            right_n[b] = rn;
        }
        Vec3 ll(kHuge, kHuge, kHuge), lh = -ll;
        int ln = 0;
        for (int b = 0; b < kBins - 1; ++b) {
            ll = vmin(ll, bins[b].lo);
            lh = vmax(lh, bins[b].hi);
            ln += bins[b].n;
            if (ln == 0 || right_n[b + 1] == 0) continue;
            double cost =
                0.125 * area(blo, bhi) + ln * area(ll, lh) + right_n[b + 1] * right_area[b + 1];
            if (cost < best_cost) {
                best_cost = cost;
                best_axis = axis;
                best_split = b;
            }
        }
    }
    int mid;
    if (best_axis < 0) {
        if (n <= 4) {
            nodes_[me].first = begin;
            nodes_[me].count = n;
            return me;
        }
        // No useful split: halve by centroid order along the longest axis.
        int axis = 0;
        Vec3 d = chi - clo;
        if (d.y > d[axis]) axis = 1;
        if (d.z > d[axis]) axis = 2;
        mid = (begin + end) / 2;
        std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                         [&](int a, int b) { return c[a][axis] < c[b][axis]; });
    } else {
        double ext = chi[best_axis] - clo[best_axis];
        auto it = std::partition(ids.begin() + begin, ids.begin() + end, [&](int id) {
            int b = std::min(kBins - 1,
                             static_cast<int>(kBins * (c[id][best_axis] - clo[best_axis]) / ext));
            return b <= best_split;
        });
        mid = static_cast<int>(it - ids.begin());
        if (mid == begin || mid == end) mid = (begin + end) / 2;
    }
    build_node(ids, lo, hi, c, begin, mid);
    int right = build_node(ids, lo, hi, c, mid, end);
    nodes_[me].first = right;
    nodes_[me].count = 0;
    return me;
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

bool Bvh::hit_surface(int id, const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                      Hit& h) const {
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
    return traverse(org, dir, tmin, tmax, skip, 0.0, nullptr, hit);
}

bool Bvh::occluded_or_hit(const Vec3& org, const Vec3& dir, double tmax, int skip,
                          double block_lim, const uint8_t* blocks, Hit& hit) const {
    return traverse(org, dir, 0.0, tmax, skip, block_lim, blocks, hit);
}

namespace {

// The ray for slab tests: per axis its origin, inverse direction and where in a node's six
// bounds (lo xyz, hi xyz) the one it meets first and the one it leaves by are.
struct Slabs {
    double o[3], inv[3];
    int first[3], last[3];
};

// Entry distance of the ray into a node's box within (t0, t1), or false when it misses. A 0 x inf
// (the ray runs in a slab's plane) is a NaN, which the comparisons' order leaves out, as if that
// slab did not limit the ray.
inline bool enter_box(const float* b, const Slabs& s, double t0, double t1, double& tnear) {
    const double ax = (static_cast<double>(b[s.first[0]]) - s.o[0]) * s.inv[0];
    const double bx = (static_cast<double>(b[s.last[0]]) - s.o[0]) * s.inv[0];
    const double ay = (static_cast<double>(b[s.first[1]]) - s.o[1]) * s.inv[1];
    const double by = (static_cast<double>(b[s.last[1]]) - s.o[1]) * s.inv[1];
    const double az = (static_cast<double>(b[s.first[2]]) - s.o[2]) * s.inv[2];
    const double bz = (static_cast<double>(b[s.last[2]]) - s.o[2]) * s.inv[2];
    t0 = ax > t0 ? ax : t0;
    t1 = bx < t1 ? bx : t1;
    t0 = ay > t0 ? ay : t0;
    t1 = by < t1 ? by : t1;
    t0 = az > t0 ? az : t0;
    t1 = bz < t1 ? bz : t1;
    tnear = t0;
    return t0 <= t1;
}

} // namespace

bool Bvh::traverse(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                   double block_lim, const uint8_t* blocks, Hit& hit) const {
    if (nodes_.empty()) return false;
    hit.surf = -1;
    double best = tmax > 0 ? tmax : kHuge;
    Slabs sl{};
    for (int a = 0; a < 3; ++a) {
        sl.o[a] = org[a];
        sl.inv[a] = 1.0 / dir[a];
        const int nearer = std::signbit(sl.inv[a]) ? 1 : 0;
        sl.first[a] = 3 * nearer + a;
        sl.last[a] = 3 * (1 - nearer) + a;
    }
    const int nsurf = static_cast<int>(scene_->surfaces.size());
    // Children are tested where their parent is visited and pushed with their entry distance; a
    // node popped once the best hit is nearer than its entry is skipped (what testing its box
    // again would find). The nearer child by centre is visited first.
    struct Item {
        int node;
        double tnear;
    };
    Item stack[128];
    int sp = 0;
    double t;
    if (!enter_box(&nodes_[0].b[0][0], sl, tmin, best, t)) return false;
    int cur = 0;
    for (;;) {
        const Node& nd = nodes_[static_cast<size_t>(cur)];
        if (nd.count > 0) {
            for (int i = nd.first; i < nd.first + nd.count; ++i) {
                const int id = prims_[static_cast<size_t>(i)];
                Hit h;
                if (hit_surface(id, org, dir, tmin, tie_limit(hit.surf, id, best), skip, h)) {
                    best = h.t;
                    hit = h;
                    if (blocks && h.t < block_lim && id < nsurf && blocks[id]) return true;
                }
            }
        } else {
            const int left = cur + 1, right = nd.first;
            const Node& l = nodes_[static_cast<size_t>(left)];
            const Node& r = nodes_[static_cast<size_t>(right)];
            double tl, tr;
            const bool hl = enter_box(&l.b[0][0], sl, tmin, best, tl);
            const bool hr = enter_box(&r.b[0][0], sl, tmin, best, tr);
            if (hl && hr) {
                double d = 0;
                for (int a = 0; a < 3; ++a)
                    d += (static_cast<double>(l.b[0][a]) + l.b[1][a] - r.b[0][a] - r.b[1][a]) *
                         dir[a];
                const bool left_first = d < 0;
                if (sp < 128) stack[sp++] = left_first ? Item{right, tr} : Item{left, tl};
                cur = left_first ? left : right;
                continue;
            }
            if (hl || hr) {
                cur = hl ? left : right;
                continue;
            }
        }
        // next: the deepest pushed node the ray still enters before the best hit
        for (;;) {
            if (sp == 0) return hit.surf >= 0;
            const Item it = stack[--sp];
            if (it.tnear <= best) {
                cur = it.node;
                break;
            }
        }
    }
}

} // namespace rt
