// ambient_cache.h: the irradiance cache's records and the octree over the scene cube that holds
// them, shared by every thread: lookups take no lock, inserts are serialised by one mutex.
#pragma once
#include "rtrace_core/vec.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>

namespace rt {

// One cached indirect value (Ward, Rubinstein & Clear 1988) with its gradients (Ward & Heckbert
// 1992). Stored in single precision: that is what the -af file holds, so a value read back from
// a file is the value the writing process used.
struct AmbientRecord {
    float pos[3] = {0, 0, 0};
    float normal[3] = {0, 0, 1}; // unit, on the side the value was computed for
    float gpos[3] = {0, 0, 0};   // translational gradient / value (1/length), in the tangent plane
    float gdir[3] = {0, 0, 0};   // rotational gradient / value (1/radian), in the tangent plane
    float value[3] = {0, 0, 0};  // irradiance / pi (cosine-weighted mean radiance)
    float radius = 0;            // validity radius: at distance radius*aa the estimated error is aa
    // -aH: the radius across udir (0: radius in every direction); radius is then the one along
    // udir (a unit tangent) and the one off the surface.
    float radius1 = 0;
    float udir[3] = {0, 0, 0};
    float weight = 1;            // ray weight the value was computed for (0.5^level as a rule)
    uint8_t level = 0;           // ambient bounces above it (0 = seen from a primary hit)
    // The work chunk that made it (ambient.h, AmbientChunk; wave 0: none, from a file or another
    // process) and its place among that chunk's records: who may see it, and the order in which
    // lookups add up what they see, so that neither depends on thread timing.
    uint32_t wave = 0, chunk = 0, seq = 0;
    const AmbientRecord* next = nullptr; // next record in the same octree node

    Vec3 p() const { return {pos[0], pos[1], pos[2]}; }
    Vec3 n() const { return {normal[0], normal[1], normal[2]}; }
    Vec3 gp() const { return {gpos[0], gpos[1], gpos[2]}; }
    Vec3 gd() const { return {gdir[0], gdir[1], gdir[2]}; }
    Vec3 ud() const { return {udir[0], udir[1], udir[2]}; }
    float reach_radius() const { return radius1 > radius ? radius1 : radius; }
    Color val() const { return {value[0], value[1], value[2]}; }
    bool valid() const; // finite, unit normal, positive radius: guards what a file gives us
};

// Octrees of records after Radiance's ambient tree, one per bounce level: a record sits in the
// deepest cell whose half size still exceeds its reach (radius * aa), and every node knows the
// largest reach of the records below it, so a lookup descends only into cells that some record
// there can reach from.
class AmbientCache {
  public:
    // cube_min/cube_size: the scene cube; levels: bounce levels kept apart (records of a higher
    // level share the last); max_records bounds the records, and half as many blocks of 8
    // nodes are made at most (see docs/ambient.md).
    AmbientCache(const Vec3& cube_min, double cube_size, double aa, size_t max_records,
                 int levels = 1);
    ~AmbientCache();
    AmbientCache(const AmbientCache&) = delete;
    AmbientCache& operator=(const AmbientCache&) = delete;

    // Copies the record in. Returns the stored copy, or nullptr when the cache is full.
    const AmbientRecord* insert(const AmbientRecord& rec);

    // Calls f(const AmbientRecord&) for every record of this level that may reach point p (and
    // some that do not). Safe against concurrent inserts; sees every record inserted before the
    // call began. A record that reaches p is visited whatever else was inserted (node reaches are
    // rounded up), so a lookup that takes only some records gets the same ones every time.
    template <class F> void visit(const Vec3& p, int level, F&& f) const;

    // Calls f(const AmbientRecord&) for every record (takes the insert lock: not for lookups).
    template <class F> void for_each(F&& f) const {
        std::lock_guard<std::mutex> lk(mu_);
        for (const AmbientRecord& r : records_)
            f(r);
    }

    size_t size() const { return count_.load(std::memory_order_relaxed); }
    size_t capacity() const { return max_records_; }
    size_t bytes() const; // memory held by records and nodes
    int levels() const { return static_cast<int>(roots_.size()); }

  private:
    struct Node {
        std::atomic<Node*> kids{nullptr}; // 8 children or none
        std::atomic<const AmbientRecord*> head{nullptr};
        std::atomic<float> reach{0}; // largest reach of a record in this node or below
    };
    struct Block {
        Node n[8];
    };
    Vec3 cmin_;
    double csize_, aa_;
    size_t max_records_;
    std::deque<Node> roots_;
    mutable std::mutex mu_;             // serialises inserts
    std::deque<AmbientRecord> records_; // stable addresses
    std::deque<Block> blocks_;
    std::atomic<size_t> count_{0}, nblocks_{0};
    static constexpr int kMaxDepth = 40;
};

template <class F> void AmbientCache::visit(const Vec3& p, int level, F&& f) const {
    struct Item {
        const Node* node;
        double x, y, z, s;
    };
    Item stack[8 * kMaxDepth + 8];
    int top = 0;
    const Node& root = roots_[static_cast<size_t>(std::min(std::max(level, 0), levels() - 1))];
    stack[top++] = {&root, cmin_.x, cmin_.y, cmin_.z, csize_};
    while (top > 0) {
        const Item it = stack[--top];
        for (const AmbientRecord* r = it.node->head.load(std::memory_order_acquire); r; r = r->next)
            f(*r);
        const Node* kids = it.node->kids.load(std::memory_order_acquire);
        if (!kids) continue;
        const double s = 0.5 * it.s;
        for (int i = 0; i < 8; ++i) {
            const Node& k = kids[i];
            const double reach = k.reach.load(std::memory_order_acquire);
            if (reach <= 0) continue;
            const double x = it.x + ((i & 1) ? s : 0), y = it.y + ((i & 2) ? s : 0),
                         z = it.z + ((i & 4) ? s : 0);
            // Records lie inside their cell: skip the cell if p is farther from it than any
            // reaches.
            const double dx = p.x < x ? x - p.x : (p.x > x + s ? p.x - x - s : 0);
            const double dy = p.y < y ? y - p.y : (p.y > y + s ? p.y - y - s : 0);
            const double dz = p.z < z ? z - p.z : (p.z > z + s ? p.z - z - s : 0);
            if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
            if (top < static_cast<int>(sizeof(stack) / sizeof(stack[0])))
                stack[top++] = {&k, x, y, z, s};
        }
    }
}

} // namespace rt
