// instance.cpp: loading the files instances and meshes place (once per file, kept while any scene
// uses them), their transforms, and carrying rays into them and hits back out.
#include "rtrace_core/instance.h"

#include "rtrace_core/error.h"
#include "rtrace_core/mesh_file.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/octree_order.h"

#include <climits>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sys/stat.h>

namespace rt {
namespace {

bool readable_file(const std::string& p, struct stat& st) {
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// getpath()'s search: a name from / or . is taken as it is; any other is looked for in each
// folder of RAYPATH (default ":/usr/local/lib/ray", the empty entry being the current folder).
// Beside the file that names it is our addition, tried last.
std::string find_file(const std::string& name, const std::string& from) {
    struct stat st;
    if (name.empty()) return "";
    if (name[0] == '/' || name[0] == '.') return readable_file(name, st) ? name : "";
    const char* env = std::getenv("RAYPATH");
    std::string path = env ? env : ":/usr/local/lib/ray";
    size_t p = 0;
    for (;;) {
        size_t e = path.find(':', p);
        std::string dir = path.substr(p, e == std::string::npos ? std::string::npos : e - p);
        std::string cand =
            dir.empty() || dir == "." ? name : (dir.back() == '/' ? dir : dir + "/") + name;
        if (readable_file(cand, st)) return cand;
        if (e == std::string::npos) break;
        p = e + 1;
    }
    size_t s = from.rfind('/');
    if (s != std::string::npos && readable_file(from.substr(0, s + 1) + name, st))
        return from.substr(0, s + 1) + name;
    return "";
}

// The key a loaded file is shared under: where it really is, and its size and time (a file
// written anew is read anew).
std::string file_key(const std::string& path) {
    char buf[PATH_MAX];
    std::string real = realpath(path.c_str(), buf) ? std::string(buf) : path;
    struct stat st;
    if (stat(path.c_str(), &st) != 0) return real;
    return real + "\n" + std::to_string(st.st_size) + "\n" + std::to_string(st.st_mtime);
}

std::mutex g_cache_mutex;
std::map<std::string, std::weak_ptr<const InstanceObject>> g_cache;
thread_local std::vector<std::string> t_loading; // files being read, outermost first

struct LoadingGuard {
    explicit LoadingGuard(const std::string& k) { t_loading.push_back(k); }
    ~LoadingGuard() { t_loading.pop_back(); }
};

// The mesh's faces as triangle records; its vertex arrays move over. `names` are the mesh's
// object names: a face's material is the object of its index (the list also holds patterns).
void add_triangles(InstanceObject& ob, MeshData& m, const std::vector<std::string>& names) {
    std::vector<const Material*> by_object(names.size(), nullptr);
    for (const auto& mat : ob.scene.materials)
        if (mat->loc.line >= 1 && static_cast<size_t>(mat->loc.line) <= names.size())
            by_object[static_cast<size_t>(mat->loc.line - 1)] = mat.get();
    TriangleMesh& tm = ob.mesh;
    tm.verts = std::move(m.verts);
    tm.normals = std::move(m.normals);
    tm.uv = std::move(m.uv);
    tm.has_uv = std::move(m.has_uv);
    tm.tris.reserve(m.tris.size());
    for (const MeshData::Tri& t : m.tris) {
        MeshTriangle tr;
        tr.v = t.v;
        tr.mat = t.mat >= 0 ? by_object[static_cast<size_t>(t.mat)] : nullptr;
        if (t.mat >= 0 && !tr.mat)
            throw user_error(ob.path + ": face material \"" + names[static_cast<size_t>(t.mat)] +
                             "\" is not a material");
        const Vec3 &a = tm.verts[t.v[0]], &b = tm.verts[t.v[1]], &c = tm.verts[t.v[2]];
        // The face normal is (v0 - v2) x (v1 - v0), as stock's mesh intersection.
        Vec3 n = cross(a - c, b - a);
        if (!(0.5 * length(n) > 0)) continue; // a degenerate face is never hit
        tr.normal = normalized(n);
        const double offset = dot(tr.normal, (a + b + c) / 3.0);
        tr.base = a - tr.normal * (dot(tr.normal, a) - offset);
        int ax = 0;
        for (int i = 1; i < 3; ++i)
            if (std::fabs(tr.normal[i]) > std::fabs(tr.normal[ax])) ax = i;
        tr.ax0 = (ax + 1) % 3;
        tr.ax1 = (ax + 2) % 3;
        tm.tris.push_back(tr);
    }
    std::vector<MeshData::Tri>().swap(m.tris);
}

// The frames a hit inside the object can carry, each instance's own then those inside it.
void list_frames(InstanceObject& ob) {
    for (const auto& in : ob.scene.instances) {
        ob.frames.push_back(&in->frame);
        for (const auto& f : in->nested)
            ob.frames.push_back(&f);
    }
}

std::shared_ptr<const InstanceObject> load_object(const std::string& path, bool mesh,
                                                  const SceneReadOptions& opt) {
    auto ob = std::make_shared<InstanceObject>();
    ob->path = path;
    ob->is_mesh = mesh;
    if (mesh) {
        MeshData m = read_mesh(path);
        ob->cube_min = m.cube_min;
        ob->cube_size = m.cube_size;
        std::vector<std::string> names;
        for (const auto& r : m.materials)
            names.push_back(r.id);
        ob->scene = scene_from_records(std::move(m.materials), path, opt);
        add_triangles(*ob, m, names);
        ob->bvh.build(ob->scene, &ob->mesh);
        ob->lo = Vec3(kHuge, kHuge, kHuge);
        ob->hi = -ob->lo;
        for (const MeshTriangle& t : ob->mesh.tris)
            for (int v : t.v)
                grow_box(ob->lo, ob->hi, ob->mesh.verts[static_cast<size_t>(v)]);
    } else {
        if (!is_octree_file(path))
            throw user_error(path + ": not an octree (an instance places an octree made by oconv)");
        ob->scene = read_scene({path}, opt);
        if (ob->scene.octree) {
            ob->cube_min = ob->scene.octree->origin();
            ob->cube_size = ob->scene.octree->size();
        }
        ob->bvh.build(ob->scene);
        scene_bounds(ob->scene, ob->lo, ob->hi);
        list_frames(*ob);
    }
    return ob;
}

std::shared_ptr<const InstanceObject> get_object(const std::string& path, bool mesh,
                                                 const SceneReadOptions& opt,
                                                 const RawRecord& r) {
    const std::string key = file_key(path) + (mesh ? "\nmesh" : "\noctree");
    for (auto& k : t_loading)
        if (k == key)
            throw user_error(r.loc.file, r.loc.line,
                             r.type + " \"" + r.id + "\": \"" + r.sargs[0] +
                                 "\" contains itself (an instance nested in itself)");
    {
        std::lock_guard<std::mutex> lock(g_cache_mutex);
        auto it = g_cache.find(key);
        if (it != g_cache.end())
            if (auto ob = it->second.lock()) return ob;
    }
    LoadingGuard guard(key);
    auto ob = load_object(path, mesh, opt);
    std::lock_guard<std::mutex> lock(g_cache_mutex);
    g_cache[key] = ob;
    return ob;
}

// The inverse of a similarity transform: the 3x3 part transposed over the squared scale.
Transform inverse(const Transform& t) {
    Transform r;
    const double s2 = t.sca * t.sca;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r.m[i][j] = t.m[j][i] / s2;
    for (int j = 0; j < 3; ++j)
        r.m[3][j] = -(t.m[3][0] * r.m[0][j] + t.m[3][1] * r.m[1][j] + t.m[3][2] * r.m[2][j]);
    r.sca = 1 / t.sca;
    return r;
}

// A mesh face's smoothed normal (its vertex normals blended by the hit's barycentric weights,
// o_mesh.c) and its (u,v), blended alike where all three vertices have them.
void mesh_hit(const TriangleMesh& tm, const MeshTriangle& tr, const Vec3& p_obj, const Vec3& dir,
              const Transform& fwd, Hit& h, bool& flat) {
    const auto& tv = tr.v;
    const Vec3 &a = tm.verts[tv[0]], &b = tm.verts[tv[1]], &c = tm.verts[tv[2]];
    Vec3 nab = cross(b - a, c - a);
    double den = length2(nab);
    double w1 = dot(cross(p_obj - a, c - a), nab) / den;
    double w2 = dot(cross(b - a, p_obj - a), nab) / den;
    double w0 = 1 - w1 - w2;
    if (tm.has_uv[tv[0]] && tm.has_uv[tv[1]] && tm.has_uv[tv[2]]) {
        h.u = w0 * tm.uv[tv[0]][0] + w1 * tm.uv[tv[1]][0] + w2 * tm.uv[tv[2]][0];
        h.v = w0 * tm.uv[tv[0]][1] + w1 * tm.uv[tv[1]][1] + w2 * tm.uv[tv[2]][1];
    } else {
        h.u = h.v = 0;
    }
    const Vec3 &n0 = tm.normals[tv[0]], &n1 = tm.normals[tv[1]], &n2 = tm.normals[tv[2]];
    if (!(length2(n0) > 0 && length2(n1) > 0 && length2(n2) > 0)) return;
    Vec3 ns = fwd.vector(n0 * w0 + n1 * w1 + n2 * w2);
    if (normalize(ns) > 0) {
        // raynormal(): a blended normal on the other side of the ray than the face's is
        // reflected about the ray so the face keeps its orientation.
        double nd = -dot(ns, dir), fd = -dot(h.normal, dir);
        if ((nd > 0) != (fd > 0)) ns = normalized(ns + dir * (2 * nd));
        h.normal = ns;
        flat = false;
    }
}

} // namespace

void scene_bounds(const Scene& scene, Vec3& lo, Vec3& hi) {
    lo = Vec3(kHuge, kHuge, kHuge);
    hi = -lo;
    for (const auto& s : scene.surfaces) {
        if (s.type == SurfType::Source) continue;
        Vec3 a, b;
        surface_bounds(s, a, b);
        lo = vmin(lo, a);
        hi = vmax(hi, b);
    }
    for (const auto& in : scene.instances) {
        if (in->lo.x > in->hi.x) continue;
        lo = vmin(lo, in->lo);
        hi = vmax(hi, in->hi);
    }
}

void add_instance(Scene& scene, const RawRecord& r, const Material* mod,
                  const SceneReadOptions& opt) {
    const bool mesh = r.type == "mesh";
    auto fail = [&](const std::string& what) {
        throw user_error(r.loc.file, r.loc.line, r.type + " \"" + r.id + "\": " + what);
    };
    if (r.sargs.empty()) fail("no file given (string arguments: file, then a transform)");
    if (!r.iargs.empty() || !r.rargs.empty()) fail("takes no integer or real arguments");
    auto in = std::make_shared<Instance>();
    in->name = r.id;
    in->loc = r.loc;
    in->object = r.object;
    in->mod = mod;
    try {
        in->fwd = transform_from_args({r.sargs.begin() + 1, r.sargs.end()});
    } catch (const Error& e) {
        fail(e.what());
    }
    if (!(in->fwd.scale() > 0)) fail("bad transform (zero scale)");
    in->inv = inverse(in->fwd);
    in->scale = in->fwd.scale();
    std::string path = find_file(r.sargs[0], r.loc.file);
    if (path.empty())
        fail(std::string("cannot find ") + (mesh ? "mesh" : "octree") + " file \"" + r.sargs[0] +
             "\" (as named, on RAYPATH, or beside " + r.loc.file + ")");
    in->obj = get_object(path, mesh, opt, r);
    const InstanceObject& ob = *in->obj;
    if (!mod)
        for (const MeshTriangle& t : ob.mesh.tris)
            if (!t.mat) fail("the mesh has faces without a material and the modifier is void");
    // Its frames: its own, then those inside it composed with it (o_instance.c's rox).
    in->frame.xf = {in->inv, in->fwd};
    in->frame.scene = &ob.scene;
    if (!scene.instances.empty()) {
        const Instance& prev = *scene.instances.back();
        in->frame.slot = prev.frame.slot + 1 + static_cast<int>(prev.nested.size());
    }
    in->nested.reserve(ob.frames.size());
    for (size_t k = 0; k < ob.frames.size(); ++k) {
        const InstanceFrame& f = *ob.frames[k];
        InstanceFrame c;
        c.xf = {in->inv.then(f.xf.to_object), f.xf.to_world.then(in->fwd)};
        c.scene = f.scene;
        c.slot = in->frame.slot + 1 + static_cast<int>(k);
        in->nested.push_back(c);
    }
    in->lo = Vec3(kHuge, kHuge, kHuge);
    in->hi = -in->lo;
    if (ob.lo.x <= ob.hi.x)
        for (int c = 0; c < 8; ++c) {
            Vec3 p((c & 1) ? ob.hi.x : ob.lo.x, (c & 2) ? ob.hi.y : ob.lo.y,
                   (c & 4) ? ob.hi.z : ob.lo.z);
            p = in->fwd.point(p);
            in->lo = vmin(in->lo, p);
            in->hi = vmax(in->hi, p);
        }
    if (in->lo.x <= in->hi.x) { // pad for the rounding of the transform
        Vec3 pad;
        for (int i = 0; i < 3; ++i)
            pad[i] = 1e-9 * (std::fabs(in->lo[i]) + std::fabs(in->hi[i])) + 1e-12;
        in->lo -= pad;
        in->hi += pad;
    }
    scene.instances.push_back(std::move(in));
}

bool Instance::intersect(const Vec3& org, const Vec3& dir, double tmin, double tmax,
                         bool from_self, Hit& h) const {
    const InstanceObject& ob = *obj;
    const Vec3 o = inv.point(org);
    const Vec3 d = inv.vector(dir) * scale; // unit length again
    double tmin_o = tmin / scale;
    if (from_self) {
        // The ray leaves a surface in here: the same surface is met again at a tiny distance.
        double size = std::max(ob.hi.x - ob.lo.x, std::max(ob.hi.y - ob.lo.y, ob.hi.z - ob.lo.z));
        double eps = 1e-9 * (std::fabs(o.x) + std::fabs(o.y) + std::fabs(o.z) + size) + 1e-7 * size;
        tmin_o = std::max(tmin_o, eps);
    }
    const double tmax_o = tmax > 0 && tmax < kHuge ? tmax / scale : kHuge;
    Hit ih;
    if (!ob.bvh.intersect(o, d, tmin_o, tmax_o, -1, ih)) return false;
    h.t = ih.t * scale;
    if (tmax > 0 && h.t >= tmax) return false;
    h.point = fwd.point(ih.point);
    h.normal = normalized(fwd.vector(ih.normal));
    const Material* m = ih.mat;
    bool flat = ih.flat;
    h.frame = ih.frame ? &nested[static_cast<size_t>(ih.frame->slot)] : &frame;
    h.u = ih.u;
    h.v = ih.v;
    if (ob.is_mesh) {
        const MeshTriangle& tr = ob.mesh.tris[static_cast<size_t>(ih.surf)];
        m = tr.mat;
        flat = true;
        mesh_hit(ob.mesh, tr, ih.point, dir, fwd, h, flat);
    } else if (!m) {
        m = ob.scene.surfaces[static_cast<size_t>(ih.surf)].mat;
        flat = ob.scene.surfaces[static_cast<size_t>(ih.surf)].is_flat();
    }
    if (mod) { // the instance's modifier replaces every material inside it, in the world's frame
        m = mod;
        flat = false;
        h.frame = nullptr;
    }
    h.mat = m;
    h.flat = flat;
    return true;
}

} // namespace rt
