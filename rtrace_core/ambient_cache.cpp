// ambient_cache.cpp: inserting records into the shared octree (one writer at a time, readers
// never blocked: every pointer is published with a release store after the data it points to).
#include "rtrace_core/ambient_cache.h"

#include <algorithm>
#include <cmath>

namespace rt {

bool AmbientRecord::valid() const {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(pos[i]) || !std::isfinite(normal[i]) || !std::isfinite(gpos[i]) ||
            !std::isfinite(gdir[i]) || !std::isfinite(value[i]) || value[i] < 0 ||
            !std::isfinite(udir[i]))
            return false;
    double l = length2(n());
    if (!(std::isfinite(radius1) && radius1 >= 0)) return false;
    if (radius1 > 0 && std::fabs(length2(ud()) - 1) >= 1e-3) return false;
    return std::isfinite(radius) && radius > 0 && std::isfinite(weight) && weight > 0 &&
           std::fabs(l - 1) < 1e-3;
}

AmbientCache::AmbientCache(const Vec3& cube_min, double cube_size, double aa, size_t max_records,
                           int levels)
    : cmin_(cube_min), csize_(cube_size > 0 ? cube_size : 1.0), aa_(aa), max_records_(max_records),
      roots_(static_cast<size_t>(std::max(1, levels))) {}

AmbientCache::~AmbientCache() = default;

const AmbientRecord* AmbientCache::insert(const AmbientRecord& rec) {
    std::lock_guard<std::mutex> lk(mu_);
    if (records_.size() >= max_records_) return nullptr;
    const Vec3 p0 = rec.p();
    double reach = rec.reach_radius() * aa_;
    // The walls of a room lie on the faces of the scene cube, and a position in single precision
    // may fall just outside it: place such a record by its nearest point in the cube and widen
    // its reach by the offset. One farther out (on a surface the cube missed) stays in the root's
    // own list, which every lookup reads.
    Node* node = &roots_[std::min<size_t>(rec.level, roots_.size() - 1)];
    double x = cmin_.x, y = cmin_.y, z = cmin_.z, s = csize_;
    const Vec3 p(std::min(std::max(p0.x, x), x + s), std::min(std::max(p0.y, y), y + s),
                 std::min(std::max(p0.z, z), z + s));
    const double off = length(p - p0);
    const bool inside = off <= 1e-4 * s;
    reach += off;
    // Rounded up, with room for the lookup's own rounding: a node's reach must never cut off a
    // record that reaches the point, or whether it is found would depend on what else is there.
    const float freach = std::nextafter(static_cast<float>(reach * (1 + 1e-6)), HUGE_VALF);
    // Radiance's avinsert(): descend while half the cell is larger than the record's reach.
    for (int depth = 0; inside && depth < kMaxDepth && 0.5 * s > reach; ++depth) {
        if (node->reach.load(std::memory_order_relaxed) < freach)
            node->reach.store(freach, std::memory_order_release);
        Node* kids = node->kids.load(std::memory_order_relaxed);
        // Nodes are bounded too: past the limit a record stays in a shallower node, where
        // lookups still find it (they read every node they pass), only with more to test.
        if (!kids && blocks_.size() >= max_records_ / 2) break;
        if (!kids) {
            blocks_.emplace_back();
            kids = blocks_.back().n;
            node->kids.store(kids, std::memory_order_release);
            nblocks_.store(blocks_.size(), std::memory_order_relaxed);
        }
        s *= 0.5;
        int b = 0;
        if (p.x > x + s) {
            x += s;
            b |= 1;
        }
        if (p.y > y + s) {
            y += s;
            b |= 2;
        }
        if (p.z > z + s) {
            z += s;
            b |= 4;
        }
        node = &kids[b];
    }
    if (node->reach.load(std::memory_order_relaxed) < freach)
        node->reach.store(freach, std::memory_order_release);
    records_.push_back(rec);
    AmbientRecord& r = records_.back();
    r.next = node->head.load(std::memory_order_relaxed);
    node->head.store(&r, std::memory_order_release);
    count_.store(records_.size(), std::memory_order_relaxed);
    return &r;
}

size_t AmbientCache::bytes() const {
    // deque storage is close to element size times count.
    return size() * sizeof(AmbientRecord) +
           nblocks_.load(std::memory_order_relaxed) * sizeof(Block);
}

} // namespace rt
