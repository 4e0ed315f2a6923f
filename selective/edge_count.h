// edge_count.h: the guide's edge pixels counted over any rectangle in constant time (a summed-area
// table): the test every selective plan asks of the guide.
#pragma once
#include "selective/guide.h"

#include <cstdint>
#include <vector>

namespace rt {

// Counts guide pixels above a threshold in any rectangle in constant time (a summed-area table).
class EdgeCount {
  public:
    EdgeCount(const Guide& g, double threshold);
    // Edge pixels in columns [x0, x1) and rows [r0, r1) (clipped to the guide).
    uint32_t count(int x0, int r0, int x1, int r1) const;
    bool any(int x0, int r0, int x1, int r1) const { return count(x0, r0, x1, r1) != 0; }
    uint64_t total() const { return count(0, 0, w_, h_); }

  private:
    int w_ = 0, h_ = 0;
    std::vector<uint32_t> sat_; // (w_+1) * (h_+1)
};

} // namespace rt
