// instance.h: the instance and mesh primitives: an octree or compiled mesh loaded once per file
// (its own scene and hierarchy) and placed any number of times; rays are carried into it.
#pragma once
#include "rtrace_core/geometry.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/xform_math.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace rt {

// The frame a hit inside instances is shaded in (stock's r->rox): the object's coordinates, for
// the patterns of the materials inside, which the object's own scene holds.
struct InstanceFrame {
    ObjectFrame xf;               // world to object and back
    const Scene* scene = nullptr; // the object's scene (its patterns)
    int slot = 0;                 // its index in InstanceObject::frames of the object holding it
};

// One loaded octree or mesh file, shared by every instance of it.
struct InstanceObject {
    std::string path;
    Scene scene; // its materials and surfaces (a mesh: its materials only)
    Bvh bvh;
    Vec3 lo, hi; // bounds of everything in it (lo > hi when empty)
    // The cube stock reads with it (an octree's header, a mesh's file): oconv places the
    // instance's voxels by it (o_instance.c), not by what it holds.
    Vec3 cube_min;
    double cube_size = 0;
    bool is_mesh = false;
    TriangleMesh mesh; // a mesh's faces, vertex normals (smooth shading) and (u,v)
    // The frames a hit inside it can carry: those of its instances (each one's own, then the
    // frames inside it, composed), indexed by InstanceFrame::slot.
    std::vector<const InstanceFrame*> frames;
};

struct Instance {
    std::string name;
    SourceLoc loc;
    int64_t object = -1;           // its object number in the octree read, -1 for none
    const Material* mod = nullptr; // non-void: replaces every material inside, as stock
    Transform fwd, inv;            // object to world and back
    double scale = 1;              // world lengths per object length
    std::shared_ptr<const InstanceObject> obj;
    Vec3 lo, hi;                       // world bounds
    InstanceFrame frame;               // its own (hits on the object's plain surfaces)
    std::vector<InstanceFrame> nested; // obj->frames[k] composed with its own, for each k

    // Closest hit in world t (tmin, tmax), tmax 0 = unlimited. `from_self`: the ray leaves this
    // instance, so hits nearer than a small relative distance are its own surface again. Fills
    // h.t, point, normal (smoothed for meshes with vertex normals), mat, flat, frame (null with
    // a replacing modifier: its patterns are the world's) and a mesh's (u,v).
    bool intersect(const Vec3& org, const Vec3& dir, double tmin, double tmax, bool from_self,
                   Hit& h) const;
};

// Reads an instance or mesh record (string arguments: file, then a transform) into
// scene.instances. `mod` is its modifier (nullptr = void). The file is found as named, on
// RAYPATH as stock does, or beside the file the record came from. Throws rt::Error.
void add_instance(Scene& scene, const RawRecord& r, const Material* mod,
                  const SceneReadOptions& opt);

// Bounds of a scene's finite surfaces and instances (lo > hi when it has none).
void scene_bounds(const Scene& scene, Vec3& lo, Vec3& hi);

} // namespace rt
