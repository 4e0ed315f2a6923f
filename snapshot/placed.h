// placed.h: snapshot's view of instances and meshes: each octree and mesh file they place is kept
// once (its polygons and triangles in its own coordinates, drawn by instanced draws), and every
// placement, nested ones flattened, becomes (file, composed transform, replacing modifier). What
// a per-pixel or per-placement pass needs (curved surfaces, whose meshes follow the view, and
// planar mirrors, each with its own reflected pass) is still moved into the world once per
// placement. Light sources inside an instance light nothing, as in qsrpict and stock.
#pragma once
#include "rtrace_core/scene.h"
#include "rtrace_core/xform_math.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rt {

struct InstanceObject;

namespace snap {

// One octree or mesh file: its polygons, then its mesh's triangles, in its own coordinates, with
// their own materials (null: void, drawn only under a replacing modifier). Surface::index is the
// position in `flat`.
struct PlacedFile {
    const InstanceObject* obj = nullptr;
    std::vector<Surface> flat;
    Vec3 centre; // of its bounds: vertices are stored relative to it, in single precision
};

// A file under one replacing modifier (or its own materials): its placements share one set of
// shading records, one index list into the file's vertices, and one instanced draw per pass.
struct PlacedGroup {
    int file = 0;
    const Material* mod = nullptr; // null: the surfaces' own materials
    std::vector<int> placements;   // into Placements::list
    // The material a flat surface is drawn with (null: not drawn).
    const Material* material(const Surface& s) const { return mod ? mod : s.mat; }
};

struct Placement {
    int group = 0;
    Transform xf;          // object to world
    uint32_t first_id = 0; // G-buffer id of the file's first flat surface here (then one each)
};

struct Placements {
    size_t own_surfaces = 0; // the scene's own surfaces (the ones that may light)
    std::vector<PlacedFile> files;
    std::vector<PlacedGroup> groups;
    std::vector<Placement> list; // depth first, in reading order
    // Flat surfaces drawn by instanced draws, over every placement.
    size_t instanced_surfaces() const;
};

// Whether a surface drawn with material `m` must be moved into the world once per placement:
// curved surfaces (their meshes follow the view), and with `reflections` the planar reflectors
// (a reflected pass of their own plane each).
bool placed_per_copy(const Surface& s, const Material& m, bool reflections);

// The surface moved by a similarity transform (a mirroring one keeps the front the front), its
// derived fields made again.
Surface moved_surface(const Surface& s, const Transform& t);

// Flattens scene.instances. The surfaces placed_per_copy says are appended to scene.surfaces
// (their index numbered on), at most `copy_limit` of them: past it the rest are left out and
// *warning says so. The flat ones are kept once per file; each placement's ids follow every
// surface of the scene, in reading order.
Placements place_instances(Scene& scene, bool reflections, size_t copy_limit, std::string* warning);

} // namespace snap
} // namespace rt
