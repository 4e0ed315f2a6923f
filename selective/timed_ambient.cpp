// timed_ambient.cpp: the ambient calculation's outermost calls timed (see timed_ambient.h).
#include "selective/timed_ambient.h"

#include <chrono>

namespace qsr {
namespace {

thread_local int t_depth = 0; // calls within calls are not timed again

} // namespace

rt::Color TimedAmbient::multambient(rt::Ray& r, const rt::Vec3& normal, const rt::Color& coef) {
    if (t_depth > 0) return inner_->multambient(r, normal, coef);
    struct Depth {
        Depth() { ++t_depth; }
        ~Depth() { --t_depth; }
    } depth;
    const auto t0 = std::chrono::steady_clock::now();
    rt::Color c = inner_->multambient(r, normal, coef);
    ns_.fetch_add(static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now() - t0).count()),
                  std::memory_order_relaxed);
    return c;
}

} // namespace qsr
