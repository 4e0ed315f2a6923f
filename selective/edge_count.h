// edge_count.h: the guide's edge pixels counted over any rectangle in constant time (a summed-area
// table): the test every selective plan asks of the guide.
#pragma once
#include "selective/guide.h"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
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

// The same counts over a guide read in bands of rows (GuideRows), for a plan made as it is traced
// (the corners mode): the summed-area table of each band is made when a count first asks for it
// and kept until released, so that memory holds the bands in flight. Thread safe. A count over
// more than two bands (a light source's extent, once) reads the bands it needs without keeping
// them.
class EdgeBands {
  public:
    EdgeBands(GuideRows& g, double threshold, int band_rows);
    uint32_t count(int x0, int r0, int x1, int r1);
    bool any(int x0, int r0, int x1, int r1) { return count(x0, r0, x1, r1) != 0; }
    // Rows above `row` are not counted again soon: their bands are let go (a later count reads
    // them again).
    void release_below(int row);
    // Bands held at once so far, at most.
    size_t most_held() const { return most_held_; }

  private:
    GuideRows& g_;
    double threshold_;
    int rows_;
    std::mutex mu_;
    std::map<int, std::unique_ptr<EdgeCount>> bands_;
    size_t most_held_ = 0;
    std::unique_ptr<EdgeCount> read(int b);
};

} // namespace rt
