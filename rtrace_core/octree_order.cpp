// octree_order.cpp: reading oconv's tree and walking it along a ray in stock's voxel order.
#include "rtrace_core/octree_order.h"

#include "rtrace_core/binary_io.h"

#include <utility>

namespace rt {

void OctreeOrder::read(BinReader& in, int objsize, const Vec3& origin, double size,
                       const std::string& what) {
    origin_ = origin;
    size_ = size;
    nodes_.assign(1, -1);
    sets_.clear();
    // Pre-order without recursion: each tree node's eight children are filled in turn.
    std::vector<std::pair<size_t, int>> open; // first child, next child to read
    auto read_node = [&](size_t slot) {
        switch (in.byte()) {
        case 0:
            nodes_[slot] = -1;
            break;
        case 1: {
            const int64_t n = in.integer(objsize);
            if (n < 0 || n > 511)
                in.fail("bad set in the " + what + " (" + std::to_string(n) + " objects)");
            if (sets_.size() > static_cast<size_t>(INT32_MAX) - 2) in.fail("damaged " + what);
            nodes_[slot] = -2 - static_cast<int32_t>(sets_.size());
            sets_.push_back(n);
            for (int64_t i = 0; i < n; ++i)
                sets_.push_back(in.integer(objsize));
            break;
        }
        case 2: {
            if (nodes_.size() > static_cast<size_t>(INT32_MAX) - 8) in.fail("damaged " + what);
            // Past this depth a voxel's side is below double precision's reach of the cube's;
            // the limit also bounds the walk's recursion.
            if (open.size() >= 128) in.fail("damaged " + what + " (more than 128 levels)");
            const size_t first = nodes_.size();
            nodes_[slot] = static_cast<int32_t>(first);
            nodes_.resize(first + 8, -1);
            open.emplace_back(first, 0);
            break;
        }
        default:
            in.fail("damaged " + what);
        }
    };
    read_node(0);
    while (!open.empty()) {
        if (open.back().second == 8) {
            open.pop_back();
            continue;
        }
        const size_t slot = open.back().first + static_cast<size_t>(open.back().second++);
        read_node(slot);
    }
}

std::vector<int64_t> OctreeOrder::objects() const {
    std::vector<int64_t> out;
    for (int32_t v : nodes_) {
        if (v > -2) continue;
        const size_t at = static_cast<size_t>(-2 - static_cast<int64_t>(v));
        for (int64_t i = 1; i <= sets_[at]; ++i)
            out.push_back(sets_[at + static_cast<size_t>(i)]);
    }
    return out;
}

// The ray, its direction flags as stock's (bit a: dir[a] > 1e-7; bit 4 + a: dir[a] < -1e-7;
// smaller components never make the ray leave a voxel), the two objects and what was found.
struct OctreeOrder::Walk {
    double dir[3];
    int flags = 0;
    int64_t a = -1, b = -1;
    int64_t found = -1;
    long steps = 0;
};

// One cube of the walk, entered at pos: the found object (return -1), or the axis along which
// the ray leaves the cube, pos moved to where it does.
int OctreeOrder::move(Walk& w, double pos[3], const double cuorg[3], double cusize,
                      int32_t node) const {
    const int32_t v = nodes_[static_cast<size_t>(node)];
    if (v >= 0) { // eight children: start in the one holding pos, step to neighbours as it leaves
        const double half = cusize * 0.5;
        double kid[3] = {cuorg[0], cuorg[1], cuorg[2]};
        int br = 0;
        for (int ax = 0; ax < 3; ++ax)
            if (pos[ax] >= cuorg[ax] + half) {
                kid[ax] += half;
                br |= 1 << ax;
            }
        for (;;) {
            const int ax = move(w, pos, kid, half, v + br);
            if (ax < 0) return -1;
            const int bit = 1 << ax;
            if (w.flags & bit) {
                if (br & bit) return ax; // past the upper half: out of this cube
                kid[ax] += half;
                br |= bit;
            } else {
                if (!(br & bit)) return ax;
                kid[ax] -= half;
                br &= ~bit;
            }
        }
    }
    if (v <= -2) { // a voxel's set: stock tests its objects from the last stored down
        const size_t at = static_cast<size_t>(-2 - static_cast<int64_t>(v));
        for (int64_t i = sets_[at]; i > 0; --i) {
            const int64_t o = sets_[at + static_cast<size_t>(i)];
            if (o == w.a || o == w.b) {
                w.found = o;
                return -1;
            }
        }
    }
    // Leave through the nearest far face along the axes the ray moves on (a guard ends a walk
    // that does not advance, which a NaN in the ray would make).
    double t = kHuge;
    int out = -1;
    for (int ax = 0; ax < 3; ++ax) {
        if (!(w.flags & (0x11 << ax))) continue;
        const double plane = (w.flags & (1 << ax)) ? cuorg[ax] + cusize : cuorg[ax];
        const double d = (plane - pos[ax]) / w.dir[ax];
        if (out < 0 || d < t) {
            t = d;
            out = ax;
        }
    }
    if (out < 0 || ++w.steps > (1L << 24)) return -1;
    for (int ax = 0; ax < 3; ++ax)
        pos[ax] += w.dir[ax] * t;
    return out;
}

int64_t OctreeOrder::first_tested(const Vec3& org, const Vec3& dir, int64_t a, int64_t b) const {
    if (nodes_.empty() || !(size_ > 0)) return -1;
    Walk w;
    w.a = a;
    w.b = b;
    const double cuorg[3] = {origin_.x, origin_.y, origin_.z};
    double pos[3] = {org.x, org.y, org.z};
    for (int ax = 0; ax < 3; ++ax) {
        w.dir[ax] = dir[ax];
        if (dir[ax] > 1e-7)
            w.flags |= 1 << ax;
        else if (dir[ax] < -1e-7)
            w.flags |= 0x10 << ax;
    }
    if (!w.flags) return -1;
    auto inside = [&](const double p[3]) {
        for (int ax = 0; ax < 3; ++ax)
            if (!(cuorg[ax] <= p[ax] && p[ax] < cuorg[ax] + size_)) return false;
        return true;
    };
    if (!inside(pos)) { // enter the cube where the ray crosses its last entry face, a little inside
        double t = 0;
        for (int ax = 0; ax < 3; ++ax) {
            double plane;
            if (w.flags & (1 << ax))
                plane = cuorg[ax];
            else if (w.flags & (0x10 << ax))
                plane = cuorg[ax] + size_;
            else
                continue;
            const double d = (plane - org[ax]) / dir[ax];
            if (d > t) t = d;
        }
        t += 1e-6; // stock's FTINY
        for (int ax = 0; ax < 3; ++ax)
            pos[ax] += dir[ax] * t;
        if (!inside(pos)) return -1;
    }
    move(w, pos, cuorg, size_, 0);
    return w.found;
}

} // namespace rt
