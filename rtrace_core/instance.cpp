// instance.cpp: loading the files instances and meshes place (once per file, kept while any scene
// uses them), their transforms, and carrying rays into them and hits back out.
#include "rtrace_core/instance.h"

#include "rtrace_core/error.h"
#include "rtrace_core/mesh_file.h"
#include "rtrace_core/octree_file.h"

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

void add_triangles(InstanceObject& ob, const MeshData& m) {
    ob.verts = m.verts;
    ob.normals = m.normals;
    ob.scene.surfaces.reserve(m.tris.size());
    ob.tri_verts.reserve(m.tris.size());
    for (size_t i = 0; i < m.tris.size(); ++i) {
        const MeshData::Tri& t = m.tris[i];
        Surface s;
        s.type = SurfType::Polygon;
        s.name = "M-Tri";
        s.loc.line = static_cast<int>(i + 1); // face number (the file is the object's path)
        s.mat = t.mat >= 0 ? ob.scene.materials[static_cast<size_t>(t.mat)].get() : nullptr;
        for (int v : t.v)
            s.verts.push_back(m.verts[static_cast<size_t>(v)]);
        // The face normal is (v0 - v2) x (v1 - v0), as stock's mesh intersection.
        Vec3 n = cross(s.verts[0] - s.verts[2], s.verts[1] - s.verts[0]);
        s.area = 0.5 * length(n);
        if (!(s.area > 0)) continue; // a degenerate face is never hit
        s.normal = normalized(n);
        s.offset = dot(s.normal, (s.verts[0] + s.verts[1] + s.verts[2]) / 3.0);
        s.index = static_cast<int>(ob.scene.surfaces.size());
        ob.scene.surfaces.push_back(std::move(s));
        ob.tri_verts.push_back(t.v);
    }
}

std::shared_ptr<const InstanceObject> load_object(const std::string& path, bool mesh,
                                                  const SceneReadOptions& opt) {
    auto ob = std::make_shared<InstanceObject>();
    ob->path = path;
    ob->is_mesh = mesh;
    if (mesh) {
        MeshData m = read_mesh(path);
        ob->scene = scene_from_records(std::move(m.materials), path, opt);
        add_triangles(*ob, m);
    } else {
        if (!is_octree_file(path))
            throw user_error(path + ": not an octree (an instance places an octree made by oconv)");
        ob->scene = read_scene({path}, opt);
    }
    ob->bvh.build(ob->scene);
    scene_bounds(ob->scene, ob->lo, ob->hi);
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
    // Patterns are evaluated with the top scene's pattern set, in world space: not inside yet.
    for (const auto& m : in->obj->scene.materials)
        if (m->pattern)
            fail("material \"" + m->name + "\" inside has a pattern (not supported in instances yet)");
    if (!mod)
        for (const auto& s : in->obj->scene.surfaces)
            if (!s.mat) fail("the mesh has faces without a material and the modifier is void");
    const InstanceObject& ob = *in->obj;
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
    const Material* m = ih.mat ? ih.mat : ob.scene.surfaces[ih.surf].mat;
    bool flat = ih.mat ? ih.flat : ob.scene.surfaces[ih.surf].is_flat();
    if (ob.is_mesh && !ih.mat) {
        const auto& tv = ob.tri_verts[ih.surf];
        const Vec3 &n0 = ob.normals[tv[0]], &n1 = ob.normals[tv[1]], &n2 = ob.normals[tv[2]];
        if (length2(n0) > 0 && length2(n1) > 0 && length2(n2) > 0) {
            // Barycentric weights of the hit (object space), the normals blended with them.
            const Vec3 &a = ob.verts[tv[0]], &b = ob.verts[tv[1]], &c = ob.verts[tv[2]];
            Vec3 nab = cross(b - a, c - a);
            double den = length2(nab);
            double w1 = dot(cross(ih.point - a, c - a), nab) / den;
            double w2 = dot(cross(b - a, ih.point - a), nab) / den;
            Vec3 ns = n0 * (1 - w1 - w2) + n1 * w1 + n2 * w2;
            ns = fwd.vector(ns);
            if (normalize(ns) > 0) {
                // raynormal(): a blended normal on the other side of the ray than the face's is
                // reflected about the ray so the face keeps its orientation.
                double nd = -dot(ns, dir), fd = -dot(h.normal, dir);
                if ((nd > 0) != (fd > 0)) ns = normalized(ns + dir * (2 * nd));
                h.normal = ns;
                flat = false;
            }
        }
    }
    if (mod) { // the instance's modifier replaces every material inside it
        m = mod;
        flat = false;
    }
    h.mat = m;
    h.flat = flat;
    return true;
}

} // namespace rt
