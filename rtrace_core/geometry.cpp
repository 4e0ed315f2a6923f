// geometry.cpp: exact double-precision intersection for Radiance's surface types and mesh
// triangles, and the BVH's traversal (its build: bvh_build.cpp).
#include "rtrace_core/geometry.h"

#include "rtrace_core/hit_ties.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/oconv_tree.h"
#include "rtrace_core/octree_order.h"

#include <algorithm>
#include <climits>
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

namespace {

// Relative epsilon for re-hitting a curved surface the ray starts on.
inline double rel_eps(const Vec3& org, double scale) {
    return 1e-9 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) + scale);
}

bool inside_polygon(const PolyData& pd, const Surface& s, const Vec3& p) {
    double px = p[pd.ax0] - s.verts[0][pd.ax0];
    double py = p[pd.ax1] - s.verts[0][pd.ax1];
    // A rectangle: the crossing test below counts its two edges along v exactly where
    // rv0 <= py < rv1, and each crossing lies at that edge's own u (the slope term is a zero).
    if (pd.rect) return py >= pd.rv0 && py < pd.rv1 && ((px < pd.ru0) != (px < pd.ru1));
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

void polygon_rect(PolyData& pd) {
    pd.rect = false;
    const size_t n = pd.u.size();
    if (n < 3) return;
    int k = 0;
    double eu[2] = {0, 0}, lo[2] = {0, 0}, hi[2] = {0, 0};
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        if (!(pd.v[i] != pd.v[j])) continue; // never crossed
        if (!(pd.u[i] == pd.u[j]) || k == 2) return;
        eu[k] = pd.u[i];
        lo[k] = std::min(pd.v[i], pd.v[j]);
        hi[k] = std::max(pd.v[i], pd.v[j]);
        ++k;
    }
    if (k != 2 || lo[0] != lo[1] || hi[0] != hi[1]) return;
    pd.rect = true;
    pd.ru0 = eu[0];
    pd.ru1 = eu[1];
    pd.rv0 = lo[0];
    pd.rv1 = hi[0];
}

bool Bvh::hit_polygon(int id, const Surface& s, const Vec3& org, const Vec3& dir, double tlo,
                      double tmax, int skip, Hit& h) const {
    if (id == skip) return false;
    const double dn = dot(s.normal, dir);
    if (dn == 0) return false;
    const PolyData& pd = poly_[static_cast<size_t>(id)];
    const double t = dot(s.normal, pd.base - org) / dn;
    if (!(t > tlo && t < tmax)) return false;
    const Vec3 p = org + dir * t;
    if (!inside_polygon(pd, s, p)) return false;
    h.t = t;
    h.surf = id;
    h.point = p;
    h.normal = s.normal;
    return true;
}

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
        // A coincident copy of the surface the ray leaves is not hit again (relative epsilon).
        return hit_polygon(id, s, org, dir,
                           std::max(tmin, 1e-12 * (std::fabs(org.x) + std::fabs(org.y) +
                                                   std::fabs(org.z) + 1e-3)),
                           tmax, skip, h);
    case SurfType::Ring: {
        if (id == skip) return false;
        double dn = dot(s.normal, dir);
        if (dn == 0) return false;
        // Distance from the plane measured from a point on it keeps precision far from the origin.
        const Vec3& base = s.p0;
        double t = dot(s.normal, base - org) / dn;
        // A coincident copy of the surface the ray leaves is not hit again (relative epsilon).
        if (!(t > std::max(tmin, 1e-12 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) +
                                          1e-3)) &&
              t < tmax))
            return false;
        Vec3 p = org + dir * t;
        double r2 = length2(p - s.p0);
        if (r2 > s.r1 * s.r1 || r2 < s.r0 * s.r0) return false;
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

bool Bvh::tie_prefers(const Hit& x, const Hit& c, const Vec3& org, const Vec3& dir,
                      double tmax) const {
    if (tmax > 0 && c.t >= tmax) return false;
    if (x.surf < 0) return true;
    if (mesh_) return c.t < x.t; // a mesh's faces: stock's mesh test keeps the strictly nearest
    const int ns = static_cast<int>(scene_->surfaces.size());
    auto info = [&](const Hit& h, int64_t& object) {
        TieHit th;
        th.t = h.t;
        th.front = dot(dir, h.normal) < 0;
        th.transparent = tie_transparent(hit_material(*scene_, h));
        if (h.surf < ns) {
            const Surface& s = scene_->surfaces[static_cast<size_t>(h.surf)];
            th.rank = s.mat->index;
            object = s.object;
        } else {
            const Instance& in = *scene_->instances[static_cast<size_t>(h.surf - ns)];
            th.placed = true;
            th.rank = in.mod ? in.mod->index : LONG_MAX;
            object = in.object;
        }
        return th;
    };
    int64_t ox = -1, oc = -1;
    const TieHit tx = info(x, ox), tc = info(c, oc);
    const bool after = tie_second_wins(tx, tc);   // stock tests x, then c
    const bool before = !tie_second_wins(tc, tx); // stock tests c, then x
    if (after == before) return after;
    // Only here, where the order decides, is a scene file's tree built (the first time).
    if (ox >= 0 && oc >= 0)
        if (const OctreeOrder* tree = voxel_order(*scene_)) {
            const int64_t first = tree->first_tested(org, dir, ox, oc);
            if (first == ox) return after;
            if (first == oc) return before;
        }
    if (tx.placed != tc.placed && tie_same_distance(x.t, c.t)) return tc.placed;
    return c.t < x.t;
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

// Entry distance of the ray into a node's box within (t0, t1), or false when it misses; Oct's bit a
// is set where dir[a] is negative (the ray meets the upper bound first). A 0 x inf (the ray runs in
// a slab's plane) is a NaN, which the comparisons' order leaves out, as if that slab did not limit
// the ray.
template <int Oct>
inline bool enter_box(const float* b, const double* o, const double* inv, double t0, double t1,
                      double& tnear) {
    constexpr int fx = (Oct & 1) ? 3 : 0, fy = (Oct & 2) ? 4 : 1, fz = (Oct & 4) ? 5 : 2;
    constexpr int lx = 3 - fx, ly = 5 - fy, lz = 7 - fz;
    const double ax = (static_cast<double>(b[fx]) - o[0]) * inv[0];
    const double bx = (static_cast<double>(b[lx]) - o[0]) * inv[0];
    const double ay = (static_cast<double>(b[fy]) - o[1]) * inv[1];
    const double by = (static_cast<double>(b[ly]) - o[1]) * inv[1];
    const double az = (static_cast<double>(b[fz]) - o[2]) * inv[2];
    const double bz = (static_cast<double>(b[lz]) - o[2]) * inv[2];
    t0 = ax > t0 ? ax : t0;
    t1 = bx < t1 ? bx : t1;
    t0 = ay > t0 ? ay : t0;
    t1 = by < t1 ? by : t1;
    t0 = az > t0 ? az : t0;
    t1 = bz < t1 ? bz : t1;
    tnear = t0;
    return t0 <= t1;
}

// Past this many nodes the child order is computed as the traversal goes (24 bytes a node).
constexpr size_t kOrderMaxNodes = 1 << 18;

} // namespace

void Bvh::make_order() {
    order_.clear();
    if (nodes_.empty() || nodes_.size() > kOrderMaxNodes) return;
    order_.assign(3 * nodes_.size(), 0.0);
    for (size_t i = 0; i < nodes_.size(); ++i) {
        const Node& nd = nodes_[i];
        if (nd.count > 0) continue;
        const Node& l = nodes_[i + 1];
        const Node& r = nodes_[static_cast<size_t>(nd.first)];
        for (int a = 0; a < 3; ++a)
            order_[3 * i + static_cast<size_t>(a)] =
                static_cast<double>(l.b[0][a]) + l.b[1][a] - r.b[0][a] - r.b[1][a];
    }
}

bool Bvh::traverse(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                   double block_lim, const uint8_t* blocks, Hit& hit) const {
    const int oct = (std::signbit(1.0 / dir.x) ? 1 : 0) | (std::signbit(1.0 / dir.y) ? 2 : 0) |
                    (std::signbit(1.0 / dir.z) ? 4 : 0);
    switch (oct) {
    case 0:
        return traverse_oct<0>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 1:
        return traverse_oct<1>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 2:
        return traverse_oct<2>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 3:
        return traverse_oct<3>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 4:
        return traverse_oct<4>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 5:
        return traverse_oct<5>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    case 6:
        return traverse_oct<6>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    default:
        return traverse_oct<7>(org, dir, tmin, tmax, skip, block_lim, blocks, hit);
    }
}

template <int Oct>
bool Bvh::traverse_oct(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                       double block_lim, const uint8_t* blocks, Hit& hit) const {
    if (nodes_.empty()) return false;
    hit.surf = -1;
    // Hits are tested up to `reach`: kTieWindow past the best one (stock may keep a farther hit
    // of a tie, by its rules), and one nearer than `accept` wins outright; tie_prefers() decides
    // the rest (and keeps tmax).
    double reach = tmax > 0 ? tmax : kHuge;
    double accept = reach;
    const double o[3] = {org.x, org.y, org.z};
    const double inv[3] = {1.0 / dir.x, 1.0 / dir.y, 1.0 / dir.z};
    const int nsurf = static_cast<int>(scene_->surfaces.size());
    const bool plain = mesh_ == nullptr;
    const Surface* surfs = scene_->surfaces.data();
    // hit_surface()'s lower limit for a polygon: a coincident copy of the surface the ray leaves
    // is not hit again (relative epsilon), the same for every polygon the ray meets.
    // A polygon nearer than stock's FTINY (1e-6, o_face.c) is not hit, as stock: a ray leaving one
    // of two faces that coincide to within that (a frozen octree's reals move them by 3e-8) does
    // not meet the other.
    const double tlo_flat =
        std::max({tmin, 1e-6, 1e-12 * (std::fabs(org.x) + std::fabs(org.y) + std::fabs(org.z) + 1e-3)});
    const double* order = order_.empty() ? nullptr : order_.data();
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
    if (!enter_box<Oct>(&nodes_[0].b[0][0], o, inv, tmin, reach, t)) return false;
    int cur = 0;
    // A surface's test writes only what a hit sets (an instance's may write more: it gets a
    // Hit of its own), so one Hit serves the whole traversal.
    Hit h;
    for (;;) {
        const Node& nd = nodes_[static_cast<size_t>(cur)];
        if (nd.count > 0) {
            for (int i = nd.first; i < nd.first + nd.count; ++i) {
                const int id = prims_[static_cast<size_t>(i)];
                const double lim = reach;
                if (plain && id >= nsurf) { // an instance: its test writes more of a Hit
                    Hit hi;
                    if (hit_surface(id, org, dir, tmin, lim, skip, hi) &&
                        (hi.t < accept || tie_prefers(hit, hi, org, dir, tmax))) {
                        hit = hi;
                        accept = hi.t - kTieWindow;
                        reach = hi.t + kTieWindow;
                    }
                    continue;
                }
                const bool found = plain && surfs[id].type == SurfType::Polygon
                                       ? hit_polygon(id, surfs[id], org, dir, tlo_flat, lim, skip, h)
                                       : hit_surface(id, org, dir, tmin, lim, skip, h);
                if (found && (h.t < accept || tie_prefers(hit, h, org, dir, tmax))) {
                    hit = h;
                    accept = h.t - kTieWindow;
                    reach = h.t + kTieWindow;
                    if (blocks && h.t < block_lim && id < nsurf && blocks[id]) return true;
                }
            }
        } else {
            const int left = cur + 1, right = nd.first;
            const Node& l = nodes_[static_cast<size_t>(left)];
            const Node& r = nodes_[static_cast<size_t>(right)];
            double tl, tr;
            const bool hl = enter_box<Oct>(&l.b[0][0], o, inv, tmin, reach, tl);
            const bool hr = enter_box<Oct>(&r.b[0][0], o, inv, tmin, reach, tr);
            if (hl && hr) {
                double d = 0;
                if (order) {
                    const double* e = order + 3 * static_cast<size_t>(cur);
                    for (int a = 0; a < 3; ++a)
                        d += e[a] * dir[a];
                } else {
                    for (int a = 0; a < 3; ++a)
                        d += (static_cast<double>(l.b[0][a]) + l.b[1][a] - r.b[0][a] -
                              r.b[1][a]) *
                             dir[a];
                }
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
            if (it.tnear <= reach) {
                cur = it.node;
                break;
            }
        }
    }
}

} // namespace rt
