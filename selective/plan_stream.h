// plan_stream.h: a selective plan in work units, as render_units traces them: made unit by unit
// from a guide read in bands (PlanStream: the memory of a few units, whatever the picture's
// height), or taken from a plan made whole (WholeUnits: a Stage asked for the whole plan).
#pragma once
#include "selective/guide.h"
#include "selective/plan.h"
#include "rtrace_core/tile.h"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace qsr {

class PlanPictureRows;

// One work unit of a plan: what is traced and written for picture rows [row0, row1).
struct PlanUnit {
    int row0 = 0, row1 = 0;
    std::vector<rt::Sample> samples; // by row, then column
    std::vector<uint8_t> first;      // parallel to samples: traced in the first pass (empty: none)
    std::vector<uint8_t> sampled;    // sparse plans: (row1 - row0) x width flags, 1 where sampled
    // Interpolated plans (adaptive): for each pixel of the rows, the cell that fills it in from
    // its corners (an index into cells, whose rows are the picture's), -1 where traced.
    std::vector<int32_t> owner;
    std::vector<rt::GridCell> cells;
};

// Fills the untraced pixels of picture row `row` of unit u (into out, 3 floats a pixel) from
// their cells' corners, row_at(r) giving picture row r: AdaptivePlan::fill_row's arithmetic.
void fill_unit_row(const PlanUnit& u, int width, int row, const std::function<const float*(int)>& row_at,
                   float* out);

// The units of a plan as render_units asks for them: a pass asks for units in increasing order,
// several at once from the thread pool's threads, and releases each once it is done with it.
class UnitSource {
  public:
    virtual ~UnitSource() = default;
    // The plan's mode, size and sample count (a plan made whole also holds the rest).
    virtual const Plan& plan() const = 0;
    virtual size_t units() const = 0;
    // The first row of unit u; units() gives the height.
    virtual int unit_row(size_t u) const = 0;
    size_t unit_of(int row) const;
    // Whether some samples are traced in a first pass over the whole picture (anchors).
    virtual bool has_first() const = 0;
    // Starts a pass over units first .. units()-1.
    virtual void begin_pass(size_t first) = 0;
    // Unit u of the pass (thread safe; the reference holds until u is released).
    virtual const PlanUnit& unit(size_t u) = 0;
    // Units below u are not asked for again in this pass.
    virtual void release_below(size_t u) = 0;
};

// The units of a plan made whole (make_plan, crop_plan, choose_anchors).
class WholeUnits : public UnitSource {
  public:
    explicit WholeUnits(const Plan& p) : plan_(p) {}
    const Plan& plan() const override { return plan_; }
    size_t units() const override { return plan_.unit_samples.size(); }
    int unit_row(size_t u) const override { return plan_.unit_row[u]; }
    bool has_first() const override { return !plan_.unit_first.empty(); }
    void begin_pass(size_t first) override;
    const PlanUnit& unit(size_t u) override;
    void release_below(size_t u) override;

  private:
    const Plan& plan_;
    std::mutex mu_;
    std::map<size_t, std::unique_ptr<PlanUnit>> made_;
};

// The plan of a guide (quadtree, adaptive, full: make_plan's, unit for unit and sample for
// sample) made as its units are asked for, from the guide's rows around them, so that memory
// holds a few units and never the whole picture: the quadtree's tiles are independent rows of
// -Ex rows, the adaptive plan's blocks bands of 4 rows (each sharing its corner rows with the
// next), and the anchors (-Ea) a choice within each band of -Ea rows. A tile (-pr, -pT) keeps
// the samples in it, as crop_plan does. The constructor makes every unit once to count the
// samples (the header's SAMPLED_PIXELS=, before a row is traced) and reads every row of the
// guide, so that a damaged guide stops the render before it starts. With `pictures` the plan's
// pictures (-Eq, -Ep) are drawn and written row by row in that pass (plan_picture_rows.h).
class PlanStream : public UnitSource {
  public:
    PlanStream(rt::GuideRows& guide, const SelectiveOptions& o, double pj, uint64_t frame_seed,
               const rt::TileRect& region, PlanPictureRows* pictures = nullptr);
    const Plan& plan() const override { return plan_; }
    size_t units() const override { return units_; }
    int unit_row(size_t u) const override;
    // Marks the anchors of choose_anchors (quadtree plans only), spacing pixels apart.
    void set_anchors(int spacing);
    bool has_first() const override { return anchors_ > 0; }
    void begin_pass(size_t first) override;
    const PlanUnit& unit(size_t u) override;
    void release_below(size_t u) override;
    // Units held at once so far, at most (for the tests: a few, whatever the height).
    size_t most_held() const { return most_held_; }

  private:
    struct Slot {
        PlanUnit unit;
        std::vector<int> leaf; // quadtree: each sample's leaf size (the anchors' choice)
        bool ready = false;
    };
    rt::GuideRows& guide_;
    SelectiveOptions o_;
    double pj_;
    uint64_t seed_;
    rt::TileRect region_;
    Plan plan_; // mode, size and counts
    size_t units_ = 0;
    int anchors_ = 0;
    // The counting pass: every guide row read; without a tile the samples are counted, not made.
    bool counting_ = false;
    uint64_t counted_ = 0;
    PlanPictureRows* pictures_ = nullptr; // drawn in the counting pass
    bool count_only() const { return counting_ && region_.empty() && !pictures_; }
    std::mutex mu_;
    std::map<size_t, std::unique_ptr<Slot>> slots_;
    size_t most_held_ = 0;
    // Quadtree: the next block of rows to plan (max(-Ex, kUnitRows) rows), the rows planned, and
    // the next band of anchors to choose.
    int block_rows_ = 0, next_block_ = 0, planned_rows_ = 0, next_anchor_row_ = 0;
    // Adaptive: the bands of blocks between grid rows, the next unit to make.
    std::map<size_t, std::unique_ptr<rt::AdaptivePlan>> bands_;
    size_t next_unit_ = 0;

    bool inside(const rt::Sample& s) const;
    Slot& slot(size_t u);
    void make_until(size_t u);
    void plan_block();
    void choose_band_anchors(int cy);
    int grid_row(size_t k) const; // adaptive: grid row k
    const rt::AdaptivePlan& band(size_t k);
    void make_adaptive_unit(size_t u);
    void make_full_unit(size_t u);
    void finish_unit(Slot& s);
};

} // namespace qsr
