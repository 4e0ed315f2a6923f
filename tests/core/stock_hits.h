// stock_hits.h: rays with the surface stock's rtrace -os named for each, and how many of them
// qsrpict's first hit names otherwise (the tie tests of octree_order_test and oconv_tree_test).
#pragma once
#include "rtrace_core/geometry.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace qsr_test {

struct StockHit {
    rt::Vec3 org, dir;
    std::string name;
};

// A file of "x y z dx dy dz name" lines.
inline std::vector<StockHit> stock_hits(const std::string& path) {
    std::ifstream in(path);
    std::vector<StockHit> out;
    StockHit h;
    while (in >> h.org.x >> h.org.y >> h.org.z >> h.dir.x >> h.dir.y >> h.dir.z >> h.name)
        out.push_back(h);
    return out;
}

// The name rtrace -os prints for a hit: the surface's; inside an instance with a modifier of its
// own, the instance's; inside a void one, the surface's in the instanced octree.
inline std::string hit_name(const rt::Scene& scene, const rt::Hit& h, const rt::Vec3& org, const rt::Vec3& dir) {
    if (h.surf < 0) return "*";
    const int ns = static_cast<int>(scene.surfaces.size());
    if (h.surf < ns) return scene.surfaces[static_cast<size_t>(h.surf)].name;
    const rt::Instance& in = *scene.instances[static_cast<size_t>(h.surf - ns)];
    if (in.mod) return in.name;
    const rt::Vec3 o = in.inv.point(org), d = in.inv.vector(dir) * in.scale;
    rt::Hit ih;
    if (!in.obj->bvh.intersect(o, d, 0.0, 0.0, -1, ih) || ih.surf < 0) return "?";
    return hit_name(in.obj->scene, ih, o, d);
}

// The rays whose first hit qsrpict names otherwise than stock (each one logged); `seen`, where
// given, counts the names stock gave.
inline int mismatches(const rt::Scene& scene, const std::vector<StockHit>& rays,
                      std::map<std::string, int>* seen = nullptr) {
    rt::Bvh bvh;
    bvh.build(scene);
    int bad = 0;
    for (const StockHit& r : rays) {
        rt::Hit h;
        bvh.intersect(r.org, r.dir, 0.0, -1, h);
        const std::string got = hit_name(scene, h, r.org, r.dir);
        if (seen) ++(*seen)[r.name];
        if (got != r.name) {
            ++bad;
            UNSCOPED_INFO("ray " << r.org.x << " " << r.org.y << " " << r.org.z << " " << r.dir.x << " " << r.dir.y
                                 << " " << r.dir.z << ": stock " << r.name << ", here " << got);
        }
    }
    return bad;
}

} // namespace qsr_test
