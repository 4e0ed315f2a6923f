// placed.cpp: instances and meshes for the preview: each file's flat surfaces kept once, every
// placement flattened, curved surfaces and planar mirrors moved into the world per placement.
#include "snapshot/placed.h"

#include "rtrace_core/instance.h"
#include "snapshot/lights.h"
#include "snapshot/tessellate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace rt {
namespace snap {
namespace {} // namespace

Surface moved_surface(const Surface& s, const Transform& t) {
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

namespace {

// A mesh triangle as a polygon of its file, in the file's coordinates.
Surface triangle_surface(const TriangleMesh& mesh, const MeshTriangle& tri, const Instance& in) {
    Surface p;
    p.type = SurfType::Polygon;
    for (int k : tri.v)
        p.verts.push_back(mesh.verts[static_cast<size_t>(k)]);
    p.normal = tri.normal;
    p.offset = dot(tri.normal, p.verts[0]);
    p.area = 0.5 * length(cross(p.verts[1] - p.verts[0], p.verts[2] - p.verts[0]));
    p.mat = tri.mat;
    p.name = in.name;
    p.loc = in.loc;
    return p;
}

struct Flattener {
    Flattener(Scene& s, bool r, size_t l) : scene(s), reflections(r), limit(l) {}
    Scene& scene;
    bool reflections;
    size_t limit; // of scene.surfaces
    size_t left_out = 0;
    Placements out;
    std::map<const InstanceObject*, int> file_of;
    std::map<std::pair<int, const Material*>, int> group_of;

    int file(const Instance& in) {
        auto it = file_of.find(in.obj.get());
        if (it != file_of.end()) return it->second;
        PlacedFile f;
        f.obj = in.obj.get();
        if (f.obj->lo.x <= f.obj->hi.x) f.centre = (f.obj->lo + f.obj->hi) * 0.5;
        for (const Surface& s : f.obj->scene.surfaces)
            if (s.type == SurfType::Polygon) f.flat.push_back(s);
        if (f.obj->is_mesh)
            for (const MeshTriangle& tri : f.obj->mesh.tris)
                f.flat.push_back(triangle_surface(f.obj->mesh, tri, in));
        for (size_t i = 0; i < f.flat.size(); ++i)
            f.flat[i].index = static_cast<int>(i);
        out.files.push_back(std::move(f));
        return file_of[in.obj.get()] = static_cast<int>(out.files.size()) - 1;
    }

    int group(int f, const Material* mod) {
        auto key = std::make_pair(f, mod);
        auto it = group_of.find(key);
        if (it != group_of.end()) return it->second;
        PlacedGroup g;
        g.file = f;
        g.mod = mod;
        out.groups.push_back(std::move(g));
        return group_of[key] = static_cast<int>(out.groups.size()) - 1;
    }

    void copy(const Surface& s, const Transform& t, const Material* m, std::string name) {
        if (scene.surfaces.size() >= limit) {
            ++left_out;
            return;
        }
        Surface p = moved_surface(s, t);
        p.mat = m;
        p.index = static_cast<int>(scene.surfaces.size());
        p.name = std::move(name);
        scene.surfaces.push_back(std::move(p));
    }

    void place(const Instance& in, const Transform& outer, const Material* mod) {
        const Transform t = in.fwd.then(outer);
        const Material* m = mod ? mod : in.mod; // the outermost replacing modifier wins
        Placement pl;
        pl.group = group(file(in), m);
        pl.xf = t;
        const PlacedGroup& g = out.groups[static_cast<size_t>(pl.group)];
        out.groups[static_cast<size_t>(pl.group)].placements.push_back(
            static_cast<int>(out.list.size()));
        out.list.push_back(pl);
        for (const Surface& s : in.obj->scene.surfaces) {
            if (s.type == SurfType::Source) continue; // a distant source inside lights nothing
            const Material* sm = m ? m : s.mat;
            if (sm && placed_per_copy(s, *sm, reflections)) copy(s, t, sm, in.name + "/" + s.name);
        }
        const PlacedFile& f = out.files[static_cast<size_t>(g.file)];
        if (in.obj->is_mesh)
            for (size_t i = f.flat.size() - in.obj->mesh.tris.size(); i < f.flat.size(); ++i) {
                const Material* sm = g.material(f.flat[i]);
                if (sm && placed_per_copy(f.flat[i], *sm, reflections))
                    copy(f.flat[i], t, sm, in.name);
            }
        for (const auto& inner : in.obj->scene.instances)
            place(*inner, t, m);
    }
};

} // namespace

bool placed_per_copy(const Surface& s, const Material& m, bool reflections) {
    if (is_curved(s)) return true;
    const Material& sm = shading_material(&m);
    return reflections && (pure_specular(sm) || sm.type == MatType::Glass);
}

size_t Placements::instanced_surfaces() const {
    size_t n = 0;
    for (const Placement& p : list)
        n += files[static_cast<size_t>(groups[static_cast<size_t>(p.group)].file)].flat.size();
    return n;
}

Placements place_instances(Scene& scene, bool reflections, size_t copy_limit,
                           std::string* warning) {
    Flattener fl(scene, reflections, scene.surfaces.size() + copy_limit);
    fl.out.own_surfaces = scene.surfaces.size();
    for (const auto& in : scene.instances)
        fl.place(*in, Transform(), nullptr);
    // Ids: every surface of the scene (its own, then the copies) first, then each placement's
    // flat surfaces in the order of the placements.
    uint64_t id = scene.surfaces.size() + 1;
    for (Placement& p : fl.out.list) {
        p.first_id = static_cast<uint32_t>(std::min<uint64_t>(id, UINT32_MAX));
        id += fl.out.files[static_cast<size_t>(fl.out.groups[static_cast<size_t>(p.group)].file)]
                  .flat.size();
    }
    if (fl.left_out && warning)
        *warning = std::to_string(fl.left_out) +
                   " curved surfaces and mirrors of instances and "
                   "meshes not drawn (more than " +
                   std::to_string(copy_limit) + " placed)";
    return std::move(fl.out);
}

} // namespace snap
} // namespace rt
