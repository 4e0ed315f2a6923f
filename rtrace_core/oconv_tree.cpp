// oconv_tree.cpp: oconv's octree built from a scene's objects: its scene cube (oconv.c, bbox.c),
// its insertion (addobject, add2full, combine) and each type's cube test (o_face.c, sphere.c,
// o_cone.c, o_instance.c, with plocate.c and clip.c), so that the tree is the one oconv writes.
#include "rtrace_core/oconv_tree.h"

#include "rtrace_core/binary_io.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace rt {

namespace {

constexpr double kTiny = 1e-6;             // FTINY: every tolerance below
constexpr double kMargin = 10 * kTiny;     // oconv's OMARGIN about the scene's bounding box
constexpr double kRoot3 = 1.732050808;     // o_cone.c's and sphere.c's own value
constexpr size_t kMaxSet = 511;            // MAXSET: a voxel holding more drops the object
enum Inc { kMiss = 0, kHit = 1, kIn = 2 }; // O_MISS, O_HIT, O_IN (a cube inside an instance)

struct Cube {
    double org[3];
    double size;
    Cube child(int i) const {
        Cube c{{org[0], org[1], org[2]}, size * 0.5};
        for (int a = 0; a < 3; ++a)
            if (i & (1 << a)) c.org[a] += c.size;
        return c;
    }
};

// plocate's answer: for each axis a, bit 2a when p is below lo - FTINY, bit 2a + 1 above hi +
// FTINY.
constexpr int kBelow = 025, kAbove = 052;
int locate(const Vec3& p, const double lo[3], const double hi[3]) {
    int loc = 0;
    for (int a = 0; a < 3; ++a) {
        if (p[a] < lo[a] - kTiny)
            loc |= 1 << (2 * a);
        else if (p[a] > hi[a] + kTiny)
            loc |= 2 << (2 * a);
    }
    return loc;
}

// Whether any part of the segment a b lies in the box (Cohen-Sutherland, as clip.c: the outer end
// moved onto the first plane it lies beyond, at most six times).
bool clip(Vec3 a, Vec3 b, const double lo[3], const double hi[3]) {
    int la = locate(a, lo, hi), lb = locate(b, lo, hi);
    for (int it = 0;; ++it) {
        if (!(la | lb)) return true;
        if (la & lb) return false;
        if (it == 6) return false;
        if (!la) {
            std::swap(a, b);
            std::swap(la, lb);
        }
        for (int i = 0; i < 3; ++i) {
            double d;
            if (la & (1 << (2 * i))) {
                d = (lo[i] - a[i]) / (b[i] - a[i]);
                a[i] = lo[i];
            } else if (la & (2 << (2 * i))) {
                d = (hi[i] - a[i]) / (b[i] - a[i]);
                a[i] = hi[i];
            } else {
                continue;
            }
            for (int j = 0; j < 3; ++j)
                if (j != i) a[j] += (b[j] - a[j]) * d;
            break;
        }
        la = locate(a, lo, hi);
    }
}

// Squared distance from p to the segment a b (fvect.c's dist2lseg).
double dist2_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const double d = length2(b - a), d1 = length2(p - a), d2 = length2(p - b);
    if (d2 > d1) {
        if (d2 - d1 > d) return d1;
    } else if (d1 - d2 > d) {
        return d2;
    }
    const double e = d + d1 - d2;
    return d1 - 0.25 * e * e / d;
}

// A polygon as getface() makes it: a closing vertex repeating the first dropped, the normal the
// sum of the fan's cross products, the offset the vertices' mean along it, the dominant axis.
struct Face {
    std::vector<Vec3> v;
    Vec3 n;
    double offset = 0;
    double area = 0;
    int ax = 0;
};

Face make_face(const Surface& s) {
    Face f;
    f.v = s.verts;
    if (f.v.size() > 3 && length2(f.v.front() - f.v.back()) <= kTiny * kTiny) f.v.pop_back();
    Vec3 e1 = f.v[1] - f.v[0];
    for (size_t i = 2; i < f.v.size(); ++i) {
        const Vec3 e2 = f.v[i] - f.v[0];
        f.n += cross(e1, e2);
        e1 = e2;
    }
    f.area = normalize(f.n);
    if (f.area == 0) return f;
    for (const Vec3& p : f.v)
        f.offset += dot(f.n, p);
    f.offset /= static_cast<double>(f.v.size());
    f.ax = std::fabs(f.n.y) > std::fabs(f.n.x) ? 1 : 0;
    if (std::fabs(f.n.z) > std::fabs(f.n[f.ax])) f.ax = 2;
    return f;
}

bool near(double a, double b) {
    return std::fabs(a - b) <= kTiny;
} // FABSEQ

// Whether p (in the face's plane) is inside it: crossings of a ray along the axis after the
// dominant one, counting a point on an edge (within FTINY) as inside (face.c's inface).
bool in_face(const Vec3& p, const Face& f) {
    const int xi = (f.ax + 1) % 3, yi = (xi + 1) % 3;
    const double x = p[xi], y = p[yi];
    int crossings = 0;
    for (size_t k = 0; k < f.v.size(); ++k) {
        const Vec3& p0 = f.v[k == 0 ? f.v.size() - 1 : k - 1];
        const Vec3& p1 = f.v[k];
        if (near(p0[yi], y) && near(p1[yi], y) && ((p0[xi] > x) != (p1[xi] > x))) return true;
        if ((p0[yi] > y) != (p1[yi] > y)) {
            const int tst = (p0[xi] > x) + (p1[xi] > x);
            if (tst == 2) {
                ++crossings;
            } else if (tst) {
                const double a = (p0[yi] - y) * (p1[xi] - x);
                const double b = (p0[xi] - x) * (p1[yi] - y);
                if (near(a, b)) return true;
                crossings += (p1[yi] > p0[yi]) != (a > b);
            } else if (near(p0[xi], x) && near(p1[xi], x)) {
                return true;
            }
        }
    }
    return crossings & 1;
}

// o_face: a vertex in the cube (grown by FTINY), else not all on one side and an edge in it, or
// the cube's diagonal across the plane meeting it inside the face.
Inc face_test(const Face& f, const Cube& cu) {
    if (f.area == 0) return kMiss;
    double lo[3], hi[3];
    for (int j = 0; j < 3; ++j) {
        lo[j] = cu.org[j] - kTiny;
        hi[j] = lo[j] + cu.size + 2.0 * kTiny;
    }
    int side = kBelow | kAbove;
    for (const Vec3& p : f.v) {
        const int l = locate(p, lo, hi);
        if (!l) return kHit;
        side &= l;
    }
    if (side) return kMiss;
    for (size_t i = 0; i < f.v.size(); ++i)
        if (clip(f.v[i], f.v[(i + 1) % f.v.size()], lo, hi)) return kHit;
    Vec3 v1, v2;
    for (int j = 0; j < 3; ++j) {
        v1[j] = f.n[j] > 0 ? lo[j] : hi[j];
        v2[j] = f.n[j] > 0 ? hi[j] : lo[j];
    }
    const double d1 = dot(v1, f.n) - f.offset;
    if (d1 > kTiny) return kMiss;
    const double d2 = dot(v2, f.n) - f.offset;
    if (d2 < -kTiny) return kMiss;
    Vec3 p;
    for (int j = 0; j < 3; ++j)
        p[j] = (v1[j] * d2 - v2[j] * d1) / (d2 - d1);
    return in_face(p, f) ? kHit : kMiss;
}

// sphere.c's o_sphere: the cube's bounding sphere against the sphere's shell.
Inc sphere_test(const Vec3& c, double r, const Cube& cu) {
    if (r <= kTiny) return kMiss;
    const double d1 = kRoot3 / 2.0 * cu.size;
    const double half = cu.size * 0.5;
    Vec3 v;
    for (int i = 0; i < 3; ++i)
        v[i] = cu.org[i] + half - c[i];
    const double d2 = dot(v, v);
    if (d2 > (r + d1 + kTiny) * (r + d1 + kTiny)) return kMiss;
    if (d1 < r) {
        if (d2 < (r - d1 - kTiny) * (r - d1 - kTiny)) return kMiss; // inside the ball
        if (d2 < (r + kTiny) * (r + kTiny)) return kHit;
    }
    for (int i = 0; i < 3; ++i) {
        if (c[i] < cu.org[i])
            v[i] = cu.org[i] - c[i];
        else if (c[i] > cu.org[i] + cu.size)
            v[i] = c[i] - (cu.org[i] + cu.size);
        else
            v[i] = 0;
    }
    return dot(v, v) <= (r + kTiny) * (r + kTiny) ? kHit : kMiss;
}

// A cone, cup, cylinder, tube or ring as getcone() orders it: the ends with the smaller radius
// first (a ring's both at its centre, inner then outer), the unit axis.
struct Cone {
    Vec3 p0, p1, ad;
    double r0 = 0, r1 = 0;
    bool ok = false;
};

Cone make_cone(const Surface& s) {
    Cone c;
    if (s.type == SurfType::Ring) {
        c.p0 = c.p1 = s.p0;
        c.r0 = std::min(s.r0, s.r1);
        c.r1 = std::max(s.r0, s.r1);
        c.ad = s.normal;
    } else {
        c.p0 = s.p0;
        c.p1 = s.p1;
        c.r0 = s.r0;
        c.r1 = s.r1;
        if (s.r0 - s.r1 > kTiny) {
            std::swap(c.p0, c.p1);
            std::swap(c.r0, c.r1);
        } else if (!(s.r1 - s.r0 > kTiny)) {
            c.r1 = c.r0; // within FTINY: oconv takes it for a cylinder of the first radius
        }
        c.ad = c.p1 - c.p0;
    }
    c.ok = normalize(c.ad) != 0;
    return c;
}

// o_cone: the segment of the cone's side nearest the cube's centre against the cube's bounding
// sphere, then clipped to the cube; where that cannot tell, the eight sub-cubes in turn, down to
// the resolution limit (then it counts as a hit).
Inc cone_test(const Cone& co, const Cube& cu, double mincusize) {
    if (!co.ok) return kMiss;
    double r = cu.size * 0.5;
    Vec3 p;
    for (int i = 0; i < 3; ++i)
        p[i] = cu.org[i] + r;
    r *= kRoot3;
    Vec3 v = p - co.p0;
    v -= co.ad * dot(v, co.ad);
    if (normalize(v) != 0) {
        const Vec3 e0 = co.p0 + v * co.r0, e1 = co.p1 + v * co.r1;
        if (dist2_segment(p, e0, e1) > (r + kTiny) * (r + kTiny)) return kMiss;
        double lo[3], hi[3];
        for (int i = 0; i < 3; ++i) {
            lo[i] = cu.org[i];
            hi[i] = cu.org[i] + cu.size;
        }
        if (clip(e0, e1, lo, hi)) return kHit;
    }
    if (cu.size * 0.5 < mincusize) return kHit;
    for (int j = 0; j < 8; ++j)
        if (cone_test(co, cu.child(j), mincusize)) return kHit;
    return kMiss;
}

// o_instance.c's o_cube: the instanced octree's (or mesh's) cube, placed by the instance's
// transform, against the voxel: inside it wholly (kIn), partly, or apart.
Inc placed_test(const Instance& in, const Cube& cu) {
    const InstanceObject& ob = *in.obj;
    double lo[3], hi[3];
    for (int j = 0; j < 3; ++j) {
        lo[j] = ob.cube_min[j];
        hi[j] = ob.cube_min[j] + ob.cube_size;
    }
    int side = kBelow | kAbove, out = 0;
    for (int i = 0; i < 8; ++i) {
        Vec3 c;
        for (int j = 0; j < 3; ++j)
            c[j] = cu.org[j] + ((i & (1 << j)) ? cu.size : 0.0);
        const int l = locate(in.inv.point(c), lo, hi);
        if (l) ++out;
        side &= l;
    }
    if (out == 0) return kIn;
    if (out < 8) return kHit;
    if (side) return kMiss;
    for (int j = 0; j < 3; ++j) {
        lo[j] = cu.org[j];
        hi[j] = cu.org[j] + cu.size;
    }
    Vec3 vert[8];
    side = kBelow | kAbove;
    for (int i = 0; i < 8; ++i) {
        Vec3 c;
        for (int j = 0; j < 3; ++j)
            c[j] = ob.cube_min[j] + ((i & (1 << j)) ? ob.cube_size : 0.0);
        vert[i] = in.fwd.point(c);
        const int l = locate(vert[i], lo, hi);
        if (!l) return kHit;
        side &= l;
    }
    if (side) return kMiss;
    static const int kStart[4] = {0, 3, 5, 6}; // four corners whose three edges cover all twelve
    for (int s : kStart)
        for (int j = 0; j < 3; ++j)
            if (clip(vert[s], vert[s ^ (1 << j)], lo, hi)) return kHit;
    return kMiss;
}

// One object of the tree: what its test needs.
struct Object {
    int64_t number = 0;
    const Surface* surf = nullptr;
    const Instance* inst = nullptr; // a volume (oconv's T_V): instances and meshes
    Face face;
    Cone cone;
};

struct Builder {
    struct Node {
        int32_t kids = -1;        // >= 0: the first of eight children
        std::vector<int64_t> set; // a leaf's objects, ascending (empty: an empty voxel)
    };
    std::vector<Node> nodes;
    const std::vector<Object>& objects;
    OconvLimits limits;
    double mincusize = 0;

    Inc test(size_t o, const Cube& cu) const {
        const Object& ob = objects[o];
        if (ob.inst) return placed_test(*ob.inst, cu);
        switch (ob.surf->type) {
        case SurfType::Polygon:
            return face_test(ob.face, cu);
        case SurfType::Sphere:
        case SurfType::Bubble:
            return sphere_test(ob.surf->p0, ob.surf->r0, cu);
        case SurfType::Source:
            return kMiss;
        default:
            return cone_test(ob.cone, cu, mincusize);
        }
    }

    // addobject: into every voxel of the node its test meets.
    void add(int32_t node, const Cube& cu, size_t o) {
        const Inc inc = test(o, cu);
        if (inc == kMiss) return;
        if (nodes[static_cast<size_t>(node)].kids >= 0) {
            for (int i = 0; i < 8; ++i)
                add(nodes[static_cast<size_t>(node)].kids + i, cu.child(i), o);
            return;
        }
        if (nodes[static_cast<size_t>(node)].set.empty()) {
            nodes[static_cast<size_t>(node)].set.push_back(static_cast<int64_t>(o));
            return;
        }
        add_to_full(node, cu, o, inc);
    }

    // add2full: a voxel wholly inside an instance, under the limit or at the resolution takes
    // the object; else it is divided and its objects go into the children again: surfaces, the
    // new one, volumes the voxel is partly in, then those it is wholly in.
    void add_to_full(int32_t node, const Cube& cu, size_t o, Inc inc) {
        std::vector<int64_t> set = nodes[static_cast<size_t>(node)].set;
        if (inc == kIn || set.size() < static_cast<size_t>(limits.objects) ||
            cu.size * 0.5 < mincusize) {
            if (set.size() >= kMaxSet) return; // oconv warns "set overflow" and leaves it out
            auto& s = nodes[static_cast<size_t>(node)].set;
            s.insert(std::upper_bound(s.begin(), s.end(), static_cast<int64_t>(o)),
                     static_cast<int64_t>(o));
            return;
        }
        const int32_t kids = static_cast<int32_t>(nodes.size());
        nodes.resize(nodes.size() + 8);
        nodes[static_cast<size_t>(node)].kids = kids;
        nodes[static_cast<size_t>(node)].set.clear();
        std::vector<char> volume(set.size(), 0), inside(set.size(), 0);
        for (size_t j = 0; j < set.size(); ++j)
            if (objects[static_cast<size_t>(set[j])].inst) {
                volume[j] = 1;
                inside[j] = test(static_cast<size_t>(set[j]), cu) == kIn;
            }
        for (int i = 0; i < 8; ++i) {
            const Cube kid = cu.child(i);
            for (size_t j = 0; j < set.size(); ++j)
                if (!volume[j]) add(kids + i, kid, static_cast<size_t>(set[j]));
            add(kids + i, kid, o);
            for (size_t j = 0; j < set.size(); ++j)
                if (volume[j] && !inside[j]) add(kids + i, kid, static_cast<size_t>(set[j]));
            for (size_t j = 0; j < set.size(); ++j)
                if (inside[j]) add(kids + i, kid, static_cast<size_t>(set[j]));
        }
    }

    // combine: eight children that are the same leaf become that leaf.
    void combine(int32_t node) {
        Node& n = nodes[static_cast<size_t>(node)];
        if (n.kids < 0) return;
        const int32_t k = n.kids;
        bool same = true;
        for (int i = 0; i < 8; ++i) {
            combine(k + i);
            const Node& c = nodes[static_cast<size_t>(k + i)];
            if (c.kids >= 0 || c.set != nodes[static_cast<size_t>(k)].set) same = false;
        }
        if (same) {
            nodes[static_cast<size_t>(node)].set = nodes[static_cast<size_t>(k)].set;
            nodes[static_cast<size_t>(node)].kids = -1;
        }
    }

    // The tree in oconv's pre-order (2 a tree, 1 a set, 0 empty), with 8-byte object numbers.
    void write(int32_t node, std::string& out) const {
        auto put = [&out](int64_t v) {
            for (int b = 7; b >= 0; --b)
                out.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * b)) & 0xff));
        };
        const Node& n = nodes[static_cast<size_t>(node)];
        if (n.kids >= 0) {
            out.push_back(2);
            for (int i = 0; i < 8; ++i)
                write(n.kids + i, out);
        } else if (!n.set.empty()) {
            out.push_back(1);
            put(static_cast<int64_t>(n.set.size()));
            for (int64_t o : n.set)
                put(objects[static_cast<size_t>(o)].number);
        } else {
            out.push_back(0);
        }
    }
};

void grow(Vec3& lo, Vec3& hi, const Vec3& p) {
    for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
    }
}

// bbox.c's circle2bbox: a circle of radius r about c in the plane of unit normal n.
void grow_circle(Vec3& lo, Vec3& hi, const Vec3& c, const Vec3& n, double r) {
    for (int i = 0; i < 3; ++i) {
        const double e = std::sqrt(1. - n[i] * n[i]) * r;
        hi[i] = std::max(hi[i], c[i] + e);
        lo[i] = std::min(lo[i], c[i] - e);
    }
}

// add2bbox: what each object adds to the scene's bounding box.
void grow_object(Vec3& lo, Vec3& hi, const Object& o) {
    if (o.inst) {
        const InstanceObject& ob = *o.inst->obj;
        for (int j = 0; j < 8; ++j) {
            Vec3 c;
            for (int i = 0; i < 3; ++i)
                c[i] = ob.cube_min[i] + ((j & (1 << i)) ? ob.cube_size : 0.0);
            grow(lo, hi, o.inst->fwd.point(c));
        }
        return;
    }
    const Surface& s = *o.surf;
    switch (s.type) {
    case SurfType::Source:
        return;
    case SurfType::Polygon:
        for (const Vec3& p : o.face.v)
            grow(lo, hi, p);
        return;
    case SurfType::Sphere:
    case SurfType::Bubble:
        for (int i = 0; i < 3; ++i) {
            Vec3 p = s.p0;
            p[i] -= s.r0;
            grow(lo, hi, p);
            p[i] += 2.0 * s.r0;
            grow(lo, hi, p);
        }
        return;
    default:
        if (!o.cone.ok) return;
        if (s.type != SurfType::Ring) grow_circle(lo, hi, o.cone.p0, o.cone.ad, o.cone.r0);
        grow_circle(lo, hi, o.cone.p1, o.cone.ad, o.cone.r1);
    }
}

// A number as rpict reads it back from the octree's header (oconv writes %.12g).
double as_written(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return std::strtod(buf, nullptr);
}

} // namespace

OctreeOrder build_oconv_tree(const Scene& scene, const OconvLimits& limits) {
    std::vector<Object> objects;
    for (const Surface& s : scene.surfaces) {
        if (s.object < 0) continue;
        Object o;
        o.number = s.object;
        o.surf = &s;
        if (s.type == SurfType::Polygon) o.face = make_face(s);
        if (s.type == SurfType::Cone || s.type == SurfType::Cup || s.type == SurfType::Cylinder ||
            s.type == SurfType::Tube || s.type == SurfType::Ring)
            o.cone = make_cone(s);
        objects.push_back(std::move(o));
    }
    for (const auto& in : scene.instances) {
        if (in->object < 0) continue;
        Object o;
        o.number = in->object;
        o.inst = in.get();
        objects.push_back(std::move(o));
    }
    // oconv adds the objects in the order it read them.
    std::stable_sort(objects.begin(), objects.end(),
                     [](const Object& a, const Object& b) { return a.number < b.number; });
    Vec3 lo(kHuge, kHuge, kHuge), hi(-kHuge, -kHuge, -kHuge);
    for (const Object& o : objects)
        grow_object(lo, hi, o);
    Cube cube{{0, 0, 0}, 0};
    if (lo.x <= hi.x) {
        for (int i = 0; i < 3; ++i) {
            lo[i] -= kMargin;
            hi[i] += kMargin;
        }
        for (int i = 0; i < 3; ++i)
            cube.size = std::max(cube.size, hi[i] - lo[i]);
        for (int i = 0; i < 3; ++i)
            cube.org[i] = (hi[i] + lo[i] - cube.size) * .5;
    }
    Builder b{{}, objects, limits, cube.size / limits.resolution - kTiny};
    b.nodes.resize(1);
    if (cube.size > 0)
        for (size_t o = 0; o < objects.size(); ++o)
            b.add(0, cube, o);
    b.combine(0);
    std::string bytes;
    b.write(0, bytes);
    BinReader in(std::move(bytes), "oconv tree", "truncated tree");
    OctreeOrder tree;
    tree.read(in, 8,
              Vec3(as_written(cube.org[0]), as_written(cube.org[1]), as_written(cube.org[2])),
              as_written(cube.size), "tree built for the scene");
    return tree;
}

const OctreeOrder& LazyOconvTree::get(const Scene& scene) const {
    std::call_once(once_, [&] { tree_ = build_oconv_tree(scene); });
    return tree_;
}

const OctreeOrder* voxel_order(const Scene& scene) {
    if (scene.octree) return scene.octree.get();
    if (scene.oconv_tree) return &scene.oconv_tree->get(scene);
    return nullptr;
}

} // namespace rt
