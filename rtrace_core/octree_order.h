// octree_order.h: the tree of an octree made by oconv, kept to tell which of two objects stock's
// ray walk tests first (what decides stock's choice between coincident surfaces).
#pragma once
#include "rtrace_core/vec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rt {

class BinReader;

// Stock traces a ray through its octree voxel by voxel (raytrace.c: localhit, raymove), testing a
// voxel's objects from the last stored down, and each object only in the first voxel that holds
// it. Where two hits tie, which one stock keeps can depend on which was tested first; our
// hierarchy does not visit objects in that order, so the tree is kept to ask.
class OctreeOrder {
  public:
    // Reads the tree as oconv stores it (pre-order: 0 empty, 1 a set of objects, 2 eight
    // children, the child of index x + 2y + 4z holding the upper half along each set bit), for
    // the cube at `origin` of side `size`. `what` names the tree in errors.
    void read(BinReader& in, int objsize, const Vec3& origin, double size, const std::string& what);
    // Every object index held in a set, in the file's order.
    std::vector<int64_t> objects() const;
    // Of objects a and b, the one stock's walk along the ray tests first: the first voxel along
    // the ray that holds either, and within a voxel the one stored later. -1 when the walk meets
    // neither (or the ray misses the cube).
    int64_t first_tested(const Vec3& org, const Vec3& dir, int64_t a, int64_t b) const;
    bool empty() const { return nodes_.empty(); }
    const Vec3& origin() const { return origin_; }
    double size() const { return size_; }
    // The tree as kept (see nodes_ and sets_ below), to compare two trees node by node.
    const std::vector<int32_t>& nodes() const { return nodes_; }
    const std::vector<int64_t>& sets() const { return sets_; }

  private:
    struct Walk;
    int move(Walk& w, double pos[3], const double cuorg[3], double cusize, int32_t node) const;
    Vec3 origin_;
    double size_ = 0;
    // Per node: >= 0 the index of its first of eight children; -1 empty; <= -2 a set, whose count
    // is at sets_[-2 - value], its objects after it.
    std::vector<int32_t> nodes_;
    std::vector<int64_t> sets_;
};

} // namespace rt
