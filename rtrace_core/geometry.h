// geometry.h: ray-surface intersection in double precision and the bounding-volume hierarchy over
// the scene.
#pragma once
#include "rtrace_core/scene.h"

#include <array>
#include <cstdint>
#include <vector>

namespace rt {

struct InstanceFrame; // instance.h

struct Hit {
    double t = kHuge;
    int surf = -1; // index into Scene::surfaces, -1 = nothing
    Vec3 point;
    Vec3 normal; // unit surface normal, oriented as the surface's front (outward, or inward for
                 // bubble/cup/tube)
    // Inside an instance or mesh (surf = its id, past the surfaces): the material it shades with
    // and whether the surface hit is flat. Null for a plain surface: its own material applies.
    const Material* mat = nullptr;
    bool flat = false;
    // The instance frame patterns are evaluated in (null: the world, the top scene's patterns),
    // and a mesh's (u,v) at the hit (Lu, Lv; 0 0 where the face has none).
    const InstanceFrame* frame = nullptr;
    double u = 0, v = 0;
};

// The material a hit shades with, and whether it is on a flat surface (polygon, ring, triangle).
inline const Material* hit_material(const Scene& scene, const Hit& h) {
    return h.mat ? h.mat : scene.surfaces[h.surf].mat;
}
inline bool hit_is_flat(const Scene& scene, const Hit& h) {
    return h.mat ? h.flat : scene.surfaces[h.surf].is_flat();
}

// Precomputed per-polygon data for the point-in-polygon test: 2-D vertices relative to the first
// vertex, projected along the normal's dominant axis.
struct PolyData {
    int ax0 = 0, ax1 = 1;
    Vec3 base; // a point of the polygon's plane near its first vertex (the mean plane, as stock)
    std::vector<double> u, v;
    // A rectangle in the projection (two edges along v, at u = ru0 and ru1 over the same v range
    // [rv0, rv1], the others along u): the crossing test reduces to two range tests, with the
    // same half-open bounds, so the answer is the crossing test's own (polygon_rect()).
    bool rect = false;
    double ru0 = 0, ru1 = 0, rv0 = 0, rv1 = 0;
};
// Fills pd's rectangle fields from its outline (pd.u, pd.v).
void polygon_rect(PolyData& pd);

// A mesh's faces, one flat record each instead of a Surface (no allocation per face). The
// intersection is the polygon's: the face's plane, then the inside test projected along the
// normal's dominant axis.
struct MeshTriangle {
    std::array<int, 3> v;          // indices into TriangleMesh::verts
    const Material* mat = nullptr; // null: the mesh's modifier applies
    Vec3 normal;                   // unit (v0 - v2) x (v1 - v0), as stock's mesh faces
    Vec3 base;                     // a point of its plane near v0
    int ax0 = 0, ax1 = 1;          // projection axes of the inside test
};
struct TriangleMesh {
    std::vector<Vec3> verts;
    std::vector<Vec3> normals; // per vertex, zero length where it has none
    std::vector<std::array<double, 2>> uv;
    std::vector<char> has_uv;
    std::vector<MeshTriangle> tris; // the non-degenerate faces, in the file's order
};

// Bounding-volume hierarchy over the finite surfaces (binned SAH, flattened, double precision),
// or over a mesh's triangles. Built in parallel over subtrees.
class Bvh {
  public:
    // `mesh`: the primitives are its triangles (ids into mesh->tris), not the scene's surfaces.
    void build(const Scene& scene, const TriangleMesh* mesh = nullptr);
    // Closest hit with t in (tmin, tmax). `skip` is a flat surface the ray leaves from (it cannot
    // hit it again); curved surfaces are re-tested with a relative epsilon.
    bool intersect(const Vec3& org, const Vec3& dir, double tmax, int skip, Hit& hit) const;
    // Same, with hits nearer than tmin left out (rays inside an instance).
    bool intersect(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                   Hit& hit) const;
    // Same, for a shadow ray: it stops at the first hit nearer than block_lim on a surface that
    // `blocks` marks (by surface index), which then is the hit returned, whatever lies nearer.
    // The caller knows that nothing before such a surface can let the ray through (opaque
    // materials; no refraction or antimatter in the scene), so the ray's value is the same.
    bool occluded_or_hit(const Vec3& org, const Vec3& dir, double tmax, int skip,
                         double block_lim, const uint8_t* blocks, Hit& hit) const;
    size_t node_count() const { return nodes_.size(); }
    // Whether the ray hits surface `surf` with t in (0, tmax), as intersect() would test it;
    // t gets the distance.
    bool hits(int surf, const Vec3& org, const Vec3& dir, double tmax, int skip, double& t) const {
        Hit h;
        if (!hit_surface(surf, org, dir, 0.0, tmax, skip, h)) return false;
        t = h.t;
        return true;
    }

  private:
    // 32 bytes: bounds in single precision, rounded outward from the double ones (the slab test
    // itself is in double precision), so two nodes share a cache line.
    struct Node {
        float b[2][3] = {{0, 0, 0}, {0, 0, 0}}; // lo, hi
        int32_t first = 0, count = 0; // leaf: primitives [first, first+count); inner: count = 0,
                                      // first = right child
    };
    struct BuildData; // bvh_build.cpp
    bool traverse(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                  double block_lim, const uint8_t* blocks, Hit& hit) const;
    // The traversal for rays of one octant (bit a set: dir[a] negative), so that which bound of
    // a box the ray meets first is known when it is compiled.
    template <int Oct>
    bool traverse_oct(const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                      double block_lim, const uint8_t* blocks, Hit& hit) const;
    // Which child of an inner node a ray visits first follows the sign of
    // sum_a (left centre - right centre)_a x dir_a; the three differences (in the traversal's own
    // double arithmetic, so the order is the same) are kept per node here, three per node, when
    // the tree is small enough that they cost little memory (empty: computed as it goes).
    std::vector<double> order_;
    void make_order();
    const Scene* scene_ = nullptr;
    const TriangleMesh* mesh_ = nullptr;
    std::vector<Node> nodes_;
    std::vector<int> prims_;
    std::vector<PolyData> poly_;
    // Whether hit c, found after x with |c.t - x.t| within kTieWindow (hit_ties.h), replaces x
    // as stock's tests would decide: by their own rules where the order does not matter, else
    // by which one stock's walk of the octree tests first (Scene::octree), else (scene files)
    // the nearer, an instance winning a near tie with a plain surface. Never past tmax (> 0).
    bool tie_prefers(const Hit& x, const Hit& c, const Vec3& org, const Vec3& dir,
                     double tmax) const;
    bool hit_surface(int id, const Vec3& org, const Vec3& dir, double tmin, double tmax, int skip,
                     Hit& h) const;
    // hit_surface() for a polygon, the same arithmetic in a small function the traversal inlines.
    bool hit_polygon(int id, const Surface& s, const Vec3& org, const Vec3& dir, double tmin,
                     double tmax, int skip, Hit& h) const;
    bool hit_triangle(int id, const Vec3& org, const Vec3& dir, double tmin, double tmax,
                      Hit& h) const;
};

// Bounds of one finite surface.
void surface_bounds(const Surface& s, Vec3& lo, Vec3& hi);
// Bounds of a triangle, padded as surface_bounds pads a polygon's.
void triangle_bounds(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& lo, Vec3& hi);

} // namespace rt
