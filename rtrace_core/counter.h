// counter.h: an event counter that many threads add to at once (rays traced, cache lookups), with
// one cache line per thread slot, read as the sum of the slots.
//
// One std::atomic that every thread increments for every ray keeps its cache line moving between
// the cores (scenes/room 512 -ab 1: two threads took 3-5% more CPU time than one for the same
// instruction count; with this counter, the same as one). Here a thread adds to its own slot,
// which no other thread writes (while there are at most kSlots threads), so the line stays in its
// core.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>

namespace rt {

class Counter {
  public:
    static constexpr unsigned kSlots = 64;

    Counter() = default;
    Counter(const Counter&) = delete;
    Counter& operator=(const Counter&) = delete;

    void add(uint64_t n = 1) { slots_[slot()].v.fetch_add(n, std::memory_order_relaxed); }
    // The sum so far; exact once the adding threads are joined.
    uint64_t load() const {
        uint64_t s = 0;
        for (const Slot& x : slots_)
            s += x.v.load(std::memory_order_relaxed);
        return s;
    }
    void reset() {
        for (Slot& x : slots_)
            x.v.store(0, std::memory_order_relaxed);
    }

    // This thread's slot: threads are numbered as they first count (two threads share a slot only
    // when more than kSlots have counted, and fetch_add keeps that exact too).
    static unsigned slot() {
        static std::atomic<unsigned> next{0};
        thread_local const unsigned mine = next.fetch_add(1, std::memory_order_relaxed) % kSlots;
        return mine;
    }

  private:
    struct alignas(64) Slot {
        std::atomic<uint64_t> v{0};
    };
    std::array<Slot, kSlots> slots_{};
};

} // namespace rt
