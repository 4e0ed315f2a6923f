// oconv_tree.h: the octree stock's oconv would build for a scene read from scene files, so that
// ties between coincident surfaces follow stock's voxel order there too (octree_order.h).
#pragma once
#include "rtrace_core/octree_order.h"

#include <mutex>

namespace rt {

struct Scene;

// oconv's limits: -n (objects in a voxel before it is divided) and -r (the cube's size over the
// smallest voxel's), with oconv 6.1's defaults (oconv.c: objlim 6, resolu 16384).
struct OconvLimits {
    int objects = 6;
    int resolution = 16384;
};

// The tree oconv builds from the scene's surfaces and instances, taken in the order of their
// object numbers (Surface::object, Instance::object: every record read, modifiers included, as
// oconv numbers them). The cube is oconv's default: the objects' bounding box (add2bbox) grown by
// 1e-5 on each side, its largest extent the size, centred; walked as rpict reads it back (%.12g).
// Each object goes into the voxels its type's own test says it meets (faces, spheres, the cone
// family, instances and meshes by their octree's or mesh's cube; sources nowhere), a voxel past
// the limit is divided, and eight equal leaves are joined again, as oconv does.
OctreeOrder build_oconv_tree(const Scene& scene, const OconvLimits& limits = {});

// A scene file's tree, built the first time a tie needs it: most scenes have none, and pay
// nothing. Safe to ask from several threads at once.
class LazyOconvTree {
  public:
    const OctreeOrder& get(const Scene& scene) const;

  private:
    mutable std::once_flag once_;
    mutable OctreeOrder tree_;
};

// The tree that says in which order stock tests the scene's objects along a ray: the octree's
// own when the scene was read from one, else the one oconv would build (on first use); null
// when there is neither.
const OctreeOrder* voxel_order(const Scene& scene);

} // namespace rt
