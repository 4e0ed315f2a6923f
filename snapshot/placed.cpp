// placed.cpp: instances and meshes flattened into world surfaces for the preview.
#include "snapshot/placed.h"

#include "rtrace_core/instance.h"

#include <algorithm>
#include <cmath>

namespace rt {
namespace snap {
namespace {

// The surface moved by a similarity transform, its derived fields made again.
Surface moved(const Surface& s, const Transform& t) {
    Surface m = s;
    const double k = t.scale();
    switch (s.type) {
    case SurfType::Polygon: {
        for (auto& v : m.verts)
            v = t.point(v);
        if (t.mirrors()) std::reverse(m.verts.begin(), m.verts.end()); // the front stays the front
        Vec3 n, c;
        for (size_t i = 0; i < m.verts.size(); ++i) {
            n += cross(m.verts[i] - m.verts[0], m.verts[(i + 1) % m.verts.size()] - m.verts[0]);
            c += m.verts[i];
        }
        c = c / static_cast<double>(m.verts.size());
        m.normal = normalized(n);
        m.offset = dot(m.normal, c);
        m.area = s.area * k * k;
        break;
    }
    case SurfType::Ring:
        m.p0 = t.point(s.p0);
        m.normal = normalized(t.vector(s.normal));
        m.r0 = s.r0 * k;
        m.r1 = s.r1 * k;
        m.offset = dot(m.normal, m.p0);
        m.area = s.area * k * k;
        break;
    case SurfType::Source:
        m.p0 = normalized(t.vector(s.p0));
        break;
    default: // spheres, bubbles, cones, cups, cylinders, tubes
        m.p0 = t.point(s.p0);
        m.p1 = t.point(s.p1);
        m.r0 = s.r0 * k;
        m.r1 = s.r1 * k;
        break;
    }
    return m;
}

void place(const Instance& in, const Transform& outer, const Material* mod, Scene& scene,
           size_t limit, size_t& left_out) {
    const Transform t = in.fwd.then(outer);
    const Material* m = mod ? mod : in.mod; // the outermost replacing modifier wins
    for (const Surface& s : in.obj->scene.surfaces) {
        if (s.type == SurfType::Source) continue; // a distant source inside lights nothing
        if (!m && !s.mat) continue;
        if (scene.surfaces.size() >= limit) {
            ++left_out;
            continue;
        }
        Surface p = moved(s, t);
        p.mat = m ? m : s.mat;
        p.index = static_cast<int>(scene.surfaces.size());
        p.name = in.name + "/" + s.name;
        scene.surfaces.push_back(std::move(p));
    }
    if (in.obj->is_mesh)
        for (const MeshTriangle& tri : in.obj->mesh.tris) {
            if (!m && !tri.mat) continue; // the placement's modifier, void
            if (scene.surfaces.size() >= limit) {
                ++left_out;
                continue;
            }
            Surface p;
            p.type = SurfType::Polygon;
            for (int k : tri.v)
                p.verts.push_back(in.obj->mesh.verts[static_cast<size_t>(k)]);
            p.normal = tri.normal;
            p.offset = dot(tri.normal, p.verts[0]);
            p.area = 0.5 * length(cross(p.verts[1] - p.verts[0], p.verts[2] - p.verts[0]));
            p = moved(p, t);
            p.mat = m ? m : tri.mat;
            p.index = static_cast<int>(scene.surfaces.size());
            p.name = in.name;
            p.loc = in.loc;
            scene.surfaces.push_back(std::move(p));
        }
    for (const auto& inner : in.obj->scene.instances)
        place(*inner, t, m, scene, limit, left_out);
}

} // namespace

size_t place_instances(Scene& scene, size_t limit, std::string* warning) {
    const size_t own = scene.surfaces.size();
    size_t left_out = 0;
    for (const auto& in : scene.instances)
        place(*in, Transform(), nullptr, scene, own + limit, left_out);
    if (left_out && warning)
        *warning = std::to_string(left_out) + " surfaces of instances and meshes not drawn (more "
                   "than " + std::to_string(limit) + " placed)";
    return own;
}

} // namespace snap
} // namespace rt
