// bvh_build_test.cpp: the BVH built over a mesh's triangles (in parallel above 8192 of them, along
// one axis above 65536, with its child order kept per node up to 2^18 nodes) finds the nearest hit
// a brute-force test of every triangle finds.
#include "rtrace_core/geometry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace {

// Möller and Trumbore's ray-triangle test, written apart from the renderer's: the distance to
// the triangle along the ray, or -1.
double moller_trumbore(const rt::Vec3& o, const rt::Vec3& d, const rt::Vec3& a, const rt::Vec3& b,
                       const rt::Vec3& c) {
    rt::Vec3 e1 = b - a, e2 = c - a, p = rt::cross(d, e2);
    double det = rt::dot(e1, p);
    if (std::fabs(det) < 1e-300) return -1;
    rt::Vec3 s = o - a;
    double u = rt::dot(s, p) / det;
    if (u < 0 || u > 1) return -1;
    rt::Vec3 q = rt::cross(s, e1);
    double v = rt::dot(d, q) / det;
    if (v < 0 || u + v > 1) return -1;
    double t = rt::dot(e2, q) / det;
    return t > 0 ? t : -1;
}

rt::TriangleMesh random_mesh(int n, std::mt19937& g) {
    std::uniform_real_distribution<double> u(0, 1);
    rt::TriangleMesh m;
    for (int i = 0; i < n; ++i) {
        rt::Vec3 c(u(g), u(g), u(g));
        rt::MeshTriangle t;
        for (int k = 0; k < 3; ++k) {
            t.v[k] = static_cast<int>(m.verts.size());
            m.verts.push_back(c + rt::Vec3(u(g) - .5, u(g) - .5, u(g) - .5) * 0.05);
        }
        const rt::Vec3 &a = m.verts[t.v[0]], &b = m.verts[t.v[1]], &d = m.verts[t.v[2]];
        t.normal = rt::normalized(rt::cross(a - d, b - a));
        t.base = a;
        int ax = 0;
        for (int k = 1; k < 3; ++k)
            if (std::fabs(t.normal[k]) > std::fabs(t.normal[ax])) ax = k;
        t.ax0 = (ax + 1) % 3;
        t.ax1 = (ax + 2) % 3;
        m.tris.push_back(t);
    }
    m.normals.resize(m.verts.size());
    m.uv.resize(m.verts.size());
    m.has_uv.resize(m.verts.size());
    return m;
}

} // namespace

TEST_CASE("bvh: a mesh's hierarchy (built on threads) finds the nearest triangle") {
    std::mt19937 g(15);
    std::uniform_real_distribution<double> u(0, 1);
    // One leaf; serial; halves built on two threads; a tree too large to keep its child order
    // per node (past 2^18 nodes it is computed as the traversal goes) and binned along one axis.
    for (int n : {7, 3000, 20000, 300000}) {
        rt::TriangleMesh mesh = random_mesh(n, g);
        rt::Scene scene;
        rt::Bvh bvh;
        bvh.build(scene, &mesh);
        if (n > 100000) CHECK(bvh.node_count() > (size_t(1) << 18));
        int hits = 0, agree = 0;
        const int rays = n > 100000 ? 150 : 600;
        for (int r = 0; r < rays; ++r) {
            rt::Vec3 o(u(g) * 3 - 1, u(g) * 3 - 1, u(g) * 3 - 1);
            rt::Vec3 target(u(g), u(g), u(g));
            rt::Vec3 d = rt::normalized(target - o);
            double best = -1;
            int best_id = -1;
            for (int i = 0; i < n; ++i) {
                const auto& t = mesh.tris[i];
                double tt = moller_trumbore(o, d, mesh.verts[t.v[0]], mesh.verts[t.v[1]],
                                            mesh.verts[t.v[2]]);
                if (tt > 0 && (best < 0 || tt < best)) best = tt, best_id = i;
            }
            rt::Hit h;
            bool hit = bvh.intersect(o, d, 0.0, -1, h);
            if (best > 0) ++hits;
            if (hit == (best > 0) &&
                (!hit || (h.surf == best_id && std::fabs(h.t - best) < 1e-9 * best)))
                ++agree;
        }
        INFO(n << " triangles: " << hits << " rays hit");
        CHECK(hits > (n > 100 ? rays / 10 : 0));
        CHECK(agree == rays);
    }
}
