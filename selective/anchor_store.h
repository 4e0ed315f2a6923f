// anchor_store.h: the ambient anchors' values (sparse_ambient.h) by cell row, kept in memory only
// while their rows are in flight: a finished row is written to an unlinked temporary file and read
// back when the samples around it are traced, so that memory holds a few bands of cells whatever
// the picture's height.
#pragma once
#include "rtrace_core/spill_file.h"
#include "rtrace_core/vec.h"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace qsr {

// One anchor's value: where it is, which way its surface faces, which surface, and the
// irradiance / pi there before the material's coefficient.
struct AnchorValue {
    rt::Vec3 p, n;
    int surf = -1;
    rt::Color v;
};

// A grid of cw x ch cells. The first pass adds values (any cells of the rows not yet committed,
// from any thread) and commits rows top down as they are done; later passes read committed rows
// (from any thread) and release those they will not read again. A row read after its release is
// read from the file again (refinement reads anywhere).
class AnchorStore {
  public:
    // A cell row as read: the values of cell x are v[start[x]] .. v[start[x + 1] - 1], in the
    // order they were added.
    struct Row {
        std::vector<AnchorValue> v;
        std::vector<uint32_t> start; // cw + 1 (empty: no values in the row)
        int count(int x) const {
            return start.empty() ? 0 : static_cast<int>(start[x + 1] - start[x]);
        }
        const AnchorValue* at(int x) const { return v.data() + start[x]; }
    };

    AnchorStore(int cw, int ch) : cw_(cw), ch_(ch), spill_("ambient anchors' values") {}
    int width() const { return cw_; }
    int height() const { return ch_; }
    // A value for cell (cx, cy), whose row is not committed yet.
    void add(int cx, int cy, const AnchorValue& v);
    // Rows below cy (at most height()) are complete: written out and let go.
    void commit_below(int cy);
    // Committed row cy, from memory or the file (a row not committed reads empty). The reference
    // holds until the row is released.
    const Row& row(int cy);
    // Rows y0 .. y1 (at most 3) into out, under one lock.
    void rows(int y0, int y1, const Row** out);
    // Rows below cy are not read again for now.
    void release_below(int cy);
    // Rows held in memory (for the tests: a few, whatever the height).
    size_t rows_held() const;

  private:
    struct Added {
        uint32_t x;
        AnchorValue v;
    };
    int cw_, ch_;
    rt::SpillFile spill_;
    mutable std::mutex mu_;
    std::map<int, std::vector<Added>> live_;   // rows being filled
    int committed_ = 0;                        // rows below this are in the file
    std::vector<uint64_t> at_;                 // where each committed row starts (committed_ + 1)
    std::map<int, std::unique_ptr<Row>> read_; // rows read back
    Row empty_;
    const Row& row_locked(int cy);
};

} // namespace qsr
