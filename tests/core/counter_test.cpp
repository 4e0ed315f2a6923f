// counter_test.cpp: the per-thread-slot event counter (rtrace_core/counter.h).
#include "rtrace_core/counter.h"

#include <catch2/catch.hpp>

#include <set>
#include <thread>
#include <vector>

TEST_CASE("a counter added to by many threads at once sums every add", "[counter]") {
    rt::Counter c;
    CHECK(c.load() == 0);
    std::vector<std::thread> ts;
    for (int t = 0; t < 8; ++t)
        ts.emplace_back([&c, t] {
            for (int i = 0; i < 100000; ++i)
                c.add(static_cast<uint64_t>(1 + t % 2));
        });
    for (auto& t : ts)
        t.join();
    CHECK(c.load() == 4 * 100000 * 1 + 4 * 100000 * 2);
    c.reset();
    CHECK(c.load() == 0);
}

TEST_CASE("threads that count get slots of their own", "[counter]") {
    std::vector<unsigned> slots(6);
    std::vector<std::thread> ts;
    for (size_t t = 0; t < slots.size(); ++t)
        ts.emplace_back([&slots, t] { slots[t] = rt::Counter::slot(); });
    for (auto& t : ts)
        t.join();
    const std::set<unsigned> distinct(slots.begin(), slots.end());
    CHECK(distinct.size() == slots.size());
    CHECK(rt::Counter::slot() == rt::Counter::slot()); // one thread keeps its slot
}
