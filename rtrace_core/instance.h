// instance.h: the instance and mesh primitives: an octree or compiled mesh loaded once per file
// (its own scene and hierarchy) and placed any number of times; rays are carried into it.
#pragma once
#include "rtrace_core/geometry.h"
#include "rtrace_core/xform_math.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace rt {

// One loaded octree or mesh file, shared by every instance of it.
struct InstanceObject {
    std::string path;
    Scene scene; // its materials and surfaces (a mesh: one triangle polygon per face)
    Bvh bvh;
    Vec3 lo, hi; // bounds of everything in it (lo > hi when empty)
    // Meshes: per surface, its three vertices, and the vertex normals (zero = none) for smooth
    // shading; (u,v) are read but nothing uses them yet (no patterns).
    bool is_mesh = false;
    std::vector<std::array<int, 3>> tri_verts;
    std::vector<Vec3> verts, normals;
};

struct Instance {
    std::string name;
    SourceLoc loc;
    const Material* mod = nullptr; // non-void: replaces every material inside, as stock
    Transform fwd, inv;            // object to world and back
    double scale = 1;              // world lengths per object length
    std::shared_ptr<const InstanceObject> obj;
    Vec3 lo, hi; // world bounds

    // Closest hit in world t (tmin, tmax), tmax 0 = unlimited. `from_self`: the ray leaves this
    // instance, so hits nearer than a small relative distance are its own surface again. Fills
    // h.t, point, normal (smoothed for meshes with vertex normals), mat and flat.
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
