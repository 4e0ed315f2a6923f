// bvh_build.cpp: building the BVH: binned SAH (16 bins, the three axes binned in one pass over
// the primitives), the two halves of a large node built on two threads (Wald, "On fast
// construction of SAH-based bounding volume hierarchies", 2007). The tree is the same whatever
// the number of threads; only the order of its nodes in memory changes.
#include "rtrace_core/geometry.h"
#include "rtrace_core/instance.h"

#include <algorithm>
#include <exception>
#include <thread>

namespace rt {

namespace {

constexpr int kBins = 16;
constexpr int kParallelMin = 8192; // a node with fewer primitives is built on its own thread
// Trees of up to this many primitives (a scene's surfaces, as a rule; not large meshes) are binned
// along all three axes: on scenes/room that costs nothing to build and takes 10% of the
// instructions off a render (fewer nodes visited per ray), for the same pictures.
constexpr size_t kAllAxesMax = 1 << 16;

double half_area(const Vec3& l, const Vec3& h) {
    Vec3 d = h - l;
    return d.x * d.y + d.y * d.z + d.z * d.x;
}

// The bin of a centre coordinate; k = kBins / the centres' extent.
inline int bin_of(double c, double lo, double k) {
    return std::min(kBins - 1, static_cast<int>((c - lo) * k));
}

// How many levels of the tree fork a thread: enough that every core has a subtree, and some
// to spare for halves of unequal size.
int spawn_levels() {
    unsigned n = std::min(16u, std::max(1u, std::thread::hardware_concurrency()));
    int levels = 0;
    while ((1u << levels) < n)
        ++levels;
    return n > 1 ? levels + 1 : 0;
}

} // namespace

void triangle_bounds(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& lo, Vec3& hi) {
    lo = vmin(a, vmin(b, c));
    hi = vmax(a, vmax(b, c));
    Vec3 pad;
    for (int i = 0; i < 3; ++i)
        pad[i] = 1e-9 * (std::fabs(lo[i]) + std::fabs(hi[i])) + 1e-12;
    lo -= pad;
    hi += pad;
}

// The primitives' boxes and centres, and the order the build sorts them into.
struct Bvh::BuildData {
    bool all_axes_ = false; // bin along all three axes, not only the longest (small trees)
    std::vector<int> ids;
    std::vector<Vec3> lo, hi, c;

    int build(std::vector<Node>& out, int begin, int end, int spawn) {
        int me = static_cast<int>(out.size());
        out.push_back(Node());
        Vec3 blo(kHuge, kHuge, kHuge), bhi = -blo, clo = blo, chi = bhi;
        for (int i = begin; i < end; ++i) {
            int id = ids[i];
            blo = vmin(blo, lo[id]);
            bhi = vmax(bhi, hi[id]);
            clo = vmin(clo, c[id]);
            chi = vmax(chi, c[id]);
        }
        for (int a = 0; a < 3; ++a) { // outward, so a float box holds its double one
            float l = static_cast<float>(blo[a]), h = static_cast<float>(bhi[a]);
            if (static_cast<double>(l) > blo[a]) l = std::nextafter(l, -HUGE_VALF);
            if (static_cast<double>(h) < bhi[a]) h = std::nextafter(h, HUGE_VALF);
            out[me].b[0][a] = l;
            out[me].b[1][a] = h;
        }
        const int n = end - begin;
        // Leaves of two; in a small tree, of one (a box test is cheaper than a surface's, and the
        // nearer of the two is then found first: scenes/room 64 -ab 1 1.7% fewer instructions;
        // leaves of three or four cost 5% and 7% more).
        int mid = n <= (all_axes_ ? 1 : 2) ? -1 : split(begin, end, blo, bhi, clo, chi);
        if (mid < 0) {
            out[me].first = begin;
            out[me].count = n;
            return me;
        }
        if (spawn > 0 && n >= kParallelMin) {
            std::vector<Node> right;
            right.reserve(2 * static_cast<size_t>(end - mid));
            std::exception_ptr failed;
            std::thread t([&] {
                try {
                    build(right, mid, end, spawn - 1);
                } catch (...) {
                    failed = std::current_exception();
                }
            });
            try {
                build(out, begin, mid, spawn - 1);
            } catch (...) {
                t.join();
                throw;
            }
            t.join();
            if (failed) std::rethrow_exception(failed);
            const int off = static_cast<int>(out.size());
            for (Node& nd : right)
                if (nd.count == 0) nd.first += off;
            out.insert(out.end(), right.begin(), right.end());
            out[me].first = off;
        } else {
            build(out, begin, mid, 0);
            out[me].first = build(out, mid, end, 0);
        }
        out[me].count = 0;
        return me;
    }

    // Bins [begin, end) along `axis` and lowers best_cost (setting best_split) where a plane
    // between two bins costs less by the SAH.
    void try_axis(int begin, int end, int axis, const Vec3& blo, const Vec3& bhi, double cl,
                  double k, double& best_cost, int& best_split) const {
        struct Bin {
            double lo[3], hi[3];
            int n;
        } bins[kBins];
        for (Bin& b : bins)
            b = {{kHuge, kHuge, kHuge}, {-kHuge, -kHuge, -kHuge}, 0};
        for (int i = begin; i < end; ++i) {
            const int id = ids[i];
            const double* l = &lo[id].x;
            const double* h = &hi[id].x;
            Bin& b = bins[bin_of((&c[id].x)[axis], cl, k)];
            for (int j = 0; j < 3; ++j) {
                b.lo[j] = std::min(b.lo[j], l[j]);
                b.hi[j] = std::max(b.hi[j], h[j]);
            }
            b.n++;
        }
        auto box_lo = [](const Bin& b) { return Vec3(b.lo[0], b.lo[1], b.lo[2]); };
        auto box_hi = [](const Bin& b) { return Vec3(b.hi[0], b.hi[1], b.hi[2]); };
        double right_area[kBins];
        int right_n[kBins];
        Vec3 rl(kHuge, kHuge, kHuge), rh = -rl;
        int rn = 0;
        for (int b = kBins - 1; b > 0; --b) {
            rl = vmin(rl, box_lo(bins[b]));
            rh = vmax(rh, box_hi(bins[b]));
            rn += bins[b].n;
            right_area[b] = rn ? half_area(rl, rh) : 0;
            right_n[b] = rn;
        }
        Vec3 ll(kHuge, kHuge, kHuge), lh = -ll;
        int ln = 0;
        for (int b = 0; b < kBins - 1; ++b) {
            ll = vmin(ll, box_lo(bins[b]));
            lh = vmax(lh, box_hi(bins[b]));
            ln += bins[b].n;
            if (ln == 0 || right_n[b + 1] == 0) continue;
            double cost = 0.125 * half_area(blo, bhi) + ln * half_area(ll, lh) +
                          right_n[b + 1] * right_area[b + 1];
            if (cost < best_cost) {
                best_cost = cost;
                best_split = b;
            }
        }
    }

    // Where [begin, end) splits (ids reordered), -1 for a leaf. In a large tree binned along the
    // axis of largest centroid extent only (Wald 2007): a third of the work of all three, for trees
    // nearly as good there. (All three for nodes of up to 12 primitives made the traced
    // instances.rad 1% cheaper and a 1M-face mesh's build 26% dearer; fewer bins for small nodes,
    // the build 10% cheaper and the tracing 13% dearer.) In a small tree (all_axes_) along all
    // three: the room's walls, shelves and books lie along every axis, and one axis's bins left
    // half again as many nodes visited per ray. (The SAH's traversal cost, 0.125 of a surface
    // test, hardly matters there: 0.02 to 0.5 gave the same instructions within 0.01%.)
    int split(int begin, int end, const Vec3& blo, const Vec3& bhi, const Vec3& clo,
              const Vec3& chi) {
        const Vec3 ext = chi - clo;
        int longest = 0;
        if (ext.y > ext[longest]) longest = 1;
        if (ext.z > ext[longest]) longest = 2;
        const int n = end - begin;
        double best_cost = n * half_area(blo, bhi);
        int best_axis = -1, best_split = -1;
        if (all_axes_) {
            for (int a = 0; a < 3; ++a) {
                if (!(ext[a] > 0)) continue;
                const double bc = best_cost; // lowered, with best_split, by a better plane
                try_axis(begin, end, a, blo, bhi, clo[a], kBins / ext[a], best_cost, best_split);
                if (best_cost < bc) best_axis = a;
            }
        } else if (ext[longest] > 0) {
            try_axis(begin, end, longest, blo, bhi, clo[longest], kBins / ext[longest], best_cost,
                     best_split);
            if (best_split >= 0) best_axis = longest;
        }
        int mid;
        if (best_axis < 0) {
            if (n <= 4) return -1;
            // No useful split: halve by centroid order along the longest axis.
            mid = (begin + end) / 2;
            std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                             [&](int a, int b) { return c[a][longest] < c[b][longest]; });
        } else {
            const int a = best_axis;
            const double cl = clo[a], k = kBins / ext[a];
            auto it = std::partition(ids.begin() + begin, ids.begin() + end, [&](int id) {
                return bin_of((&c[id].x)[a], cl, k) <= best_split;
            });
            mid = static_cast<int>(it - ids.begin());
            if (mid == begin || mid == end) mid = (begin + end) / 2;
        }
        return mid;
    }
};

void Bvh::build(const Scene& scene, const TriangleMesh* mesh) {
    scene_ = &scene;
    mesh_ = mesh;
    nodes_.clear();
    order_.clear();
    prims_.clear();
    poly_.clear();
    BuildData bd;
    if (mesh) {
        const size_t nt = mesh->tris.size();
        bd.ids.resize(nt);
        bd.lo.resize(nt);
        bd.hi.resize(nt);
        bd.c.resize(nt);
        for (size_t i = 0; i < nt; ++i) {
            const auto& v = mesh->tris[i].v;
            bd.ids[i] = static_cast<int>(i);
            triangle_bounds(mesh->verts[v[0]], mesh->verts[v[1]], mesh->verts[v[2]], bd.lo[i],
                            bd.hi[i]);
            bd.c[i] = (bd.lo[i] + bd.hi[i]) * 0.5;
        }
    } else {
        poly_.assign(scene.surfaces.size(), PolyData());
        const size_t nprim = scene.surfaces.size() + scene.instances.size();
        bd.lo.resize(nprim);
        bd.hi.resize(nprim);
        bd.c.resize(nprim);
        bd.ids.reserve(nprim);
        for (size_t k = 0; k < scene.instances.size(); ++k) { // instances follow the surfaces
            const Instance& in = *scene.instances[k];
            if (in.lo.x > in.hi.x) continue; // nothing in it
            int id = static_cast<int>(scene.surfaces.size() + k);
            bd.ids.push_back(id);
            bd.lo[id] = in.lo;
            bd.hi[id] = in.hi;
            bd.c[id] = (in.lo + in.hi) * 0.5;
        }
        for (const auto& s : scene.surfaces) {
            if (s.type == SurfType::Source) continue;
            bd.ids.push_back(s.index);
            surface_bounds(s, bd.lo[s.index], bd.hi[s.index]);
            bd.c[s.index] = (bd.lo[s.index] + bd.hi[s.index]) * 0.5;
            if (s.type == SurfType::Polygon) {
                PolyData& pd = poly_[s.index];
                int ax = 0;
                for (int i = 1; i < 3; ++i)
                    if (std::fabs(s.normal[i]) > std::fabs(s.normal[ax])) ax = i;
                pd.ax0 = (ax + 1) % 3;
                pd.ax1 = (ax + 2) % 3;
                // A slightly non-planar polygon is intersected in its mean plane (Newell normal
                // through the vertex average), as stock Radiance does, measured from near the
                // first vertex.
                pd.base = s.verts[0] - s.normal * (dot(s.normal, s.verts[0]) - s.offset);
                pd.u.reserve(s.verts.size());
                pd.v.reserve(s.verts.size());
                for (auto& v : s.verts) {
                    pd.u.push_back(v[pd.ax0] - s.verts[0][pd.ax0]);
                    pd.v.push_back(v[pd.ax1] - s.verts[0][pd.ax1]);
                }
                polygon_rect(pd);
            }
        }
    }
    if (bd.ids.empty()) return;
    nodes_.reserve(2 * bd.ids.size());
    bd.all_axes_ = bd.ids.size() <= kAllAxesMax;
    bd.build(nodes_, 0, static_cast<int>(bd.ids.size()), spawn_levels());
    prims_ = std::move(bd.ids);
    make_order();
}

} // namespace rt
