// threads.h: running one work function on n threads (n = 1: on the caller's own thread).
#pragma once
#include <thread>
#include <vector>

namespace rt {

// Calls work() on each of n threads and waits for all; work shares its tasks out itself (an
// atomic counter) and must not throw.
template <class F> void run_threads(int n, F&& work) {
    if (n <= 1) {
        work();
        return;
    }
    std::vector<std::thread> pool;
    for (int t = 0; t < n; ++t)
        pool.emplace_back(work);
    for (auto& t : pool)
        t.join();
}

} // namespace rt
