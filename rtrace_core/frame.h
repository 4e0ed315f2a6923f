// frame.h: rendering a picture: the ray for each pixel (with -pj jitter), rpict's -ps/-pt adaptive
// sampling plan, and the thread pool that hands finished scanlines out in order.
#pragma once
#include "rtrace_core/render.h"
#include "rtrace_core/rng.h"
#include "rtrace_core/source_drawing.h"
#include "rtrace_core/tile.h"
#include "rtrace_core/view.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

namespace rt {

// rpict's bigdiff(): any channel of a differs from b's by more than md relative to the other.
inline bool bigdiff(const float* a, const float* b, double md) {
    for (int i = 0; i < 3; ++i)
        if (a[i] - b[i] > md * b[i] || b[i] - a[i] > md * a[i]) return true;
    return false;
}

// The bilinear interpolation of a cell's corners (c00 at column xa row ra, c10 at xb ra, c01 at
// xa rb, c11 at xb rb; closed ranges) at column x, row r: what the -ps plan writes there if the
// cell is not split.
inline void bilinear_at(const float* c00, const float* c10, const float* c01, const float* c11, int xa, int ra,
                        int xb, int rb, int x, int r, float* out) {
    const double u = xb > xa ? static_cast<double>(x - xa) / (xb - xa) : 0.0;
    const double v = rb > ra ? static_cast<double>(r - ra) / (rb - ra) : 0.0;
    for (int i = 0; i < 3; ++i)
        out[i] = static_cast<float>((1 - u) * (1 - v) * c00[i] + u * (1 - v) * c10[i] + (1 - u) * v * c01[i] +
                                    u * v * c11[i]);
}


struct FrameOptions {
    int xres = 512, yres = 512; // after normaspect()
    double pj = 0.67;
    int ps = 4;
    double pt = 0.05;
    int threads = 1;
    uint64_t seed = 0; // 0 = rpict's -u- (deterministic)
    // The -ps plan guided (qsrpict -Em corners): a cell between grid corners (closed ranges of
    // columns xa..xb and rows ra..rb, rows from the top) for which split(xa, ra, xb, rb) is true
    // is split whatever its corners show; with contrast false only split() splits (no -pt test).
    std::function<bool(int, int, int, int)> split;
    bool contrast = true;
    // The prediction test (qsrpict -Eb, 0 = off, rpict's plan): a cell split by the -pt test (or
    // by split()) compares its new samples (edge midpoints and centre) with the bilinear
    // interpolation of its corners; where every one agrees within `predict` (bigdiff), its
    // sub-cells are interpolated, not tested again (split() still splits them), so that a smooth
    // gradient is not refined down to single pixels (predict_split.h).
    double predict = 0;
    // The sampling spacing over a rectangle of pixels (columns xa..xb-1, rows ra..rb-1 from the
    // top): sources narrower than it where they lie are painted in after sampling (rpict: its
    // -ps everywhere; empty: ps). A guided plan is finer where its guide has edges.
    std::function<int(int, int, int, int)> spacing_at;
    // A tile of the picture (qsrpict -pr; empty: the whole picture): only the chunks that reach
    // it are traced (and, with -ps N, the band above it, whose last grid row it takes over), in
    // the chunks, and so with the random streams, of the whole picture (tile.h).
    TileRect region;
};

// A cell of a -ps grid interpolated from its four traced corners: closed ranges of columns
// xa..xb and rows ra..rb (rows from the top).
struct GridCell {
    int xa = 0, ra = 0, xb = 0, rb = 0;
};

// What a guided -ps render traced (FrameRenderer::record), handed out band by band as the band's
// rows are emitted, so that nothing of it is kept for the whole picture: the traced flags of rows
// r0..r1 (xres a row, 1 where a ray was traced) and the cells of the band's chunks interpolated
// from their corners (closed ranges, down to the next band's first row).
struct FrameRecord {
    std::function<void(int r0, int r1, const std::vector<uint8_t>& traced, const std::vector<GridCell>& cells)> band;
};

// Pixels across a work chunk (run_chunks): fixed, so that the chunks, and what the ambient
// cache's records each chunk sees, do not depend on the thread count. Narrow enough that the
// costliest column of chunks (each waits for the one above it) does not hold up two threads
// (scenes/room 256 at -ab 2: one 64-pixel column was 60% of the work).
constexpr int kChunkWidth = 32;

// The width of a chunk and the height of a band for a -ps spacing (FrameRenderer::render): a tile
// whose edges fall on them shares no chunk with its neighbours.
inline int chunk_span(int ps) { return ps <= 1 ? kChunkWidth : ps * (kChunkWidth / ps > 1 ? kChunkWidth / ps : 1); }
inline int band_height(int ps) { return ps <= 1 ? 4 : ps; }

class FrameRenderer {
  public:
    FrameRenderer(const Renderer& ren, const View& view, const FrameOptions& fo);
    // The tile this frame renders (-pr, -pT; empty: the whole picture).
    const TileRect& region() const { return fo_.region; }

    // Traces pixel x (from the left), y (from the bottom) with its jitter; black outside a fisheye.
    Color pixel(int x, int y) const;
    // Traces the ray through image point (px, py) in pixel units with its own random stream.
    Color trace_point(double px, double py, uint64_t seed) const;

    // Renders rows [first_row, yres) (row 0 = top) with the -ps plan and calls emit(row, rgb) for
    // every row in order from the calling thread. `stop` (may be null) aborts between bands.
    // With a region, only its rows are emitted, rgb pointing at its first column (region.x0).
    void render(int first_row, const std::function<void(int row, const float* rgb)>& emit,
                const std::atomic<bool>* stop = nullptr);
    // Pixels traced so far, each counted once (-ps interpolates the rest; a chunk traces its
    // right grid column again, as the next chunk does, and keeps only its own).
    uint64_t pixels_traced() const { return traced_.load(); }
    // Hands what render() traces and interpolates to *rec (null: not kept); call before render().
    void record(FrameRecord* rec) { record_ = rec; }
    double progress() const {
        return static_cast<double>(rows_done_.load()) / (fo_.region.empty() ? fo_.yres : fo_.region.height());
    }

    // Runs work(wave, index) for every chunk of `waves` waves of `per_wave` chunks on `threads`
    // threads, each inside an AmbientChunkScope and only once chunks (wave-1, index-1..index+1)
    // are done (ambient.h: then so is the chunk's whole cone, and the records it sees, and so the
    // picture, depend neither on the thread count nor on timing). The first ready chunk in
    // reading order goes first, so one thread works in reading order, and at most per_wave chunks
    // run at once (a chunk waits for the one above it). Calls wave_done(wave) (may be empty) from
    // the calling thread for every wave in order once its chunks are done, and starts no chunk
    // per_wave waves or more below the last wave it handed out (a slow wave_done holds the
    // threads back, so that the waves in flight stay per_wave deep); `stop` (may be null)
    // keeps further chunks from starting. A call numbers its waves after the previous call's,
    // and its chunks see every record made in earlier calls. One call at a time.
    void run_chunks(int waves, int per_wave, int threads,
                    const std::function<void(int wave, int index)>& work,
                    const std::function<void(int wave)>& wave_done,
                    const std::atomic<bool>* stop) const;

    // With secondary bounces cached (-ab 2 and up, -aa > 0), traces an 8 x 8 grid of the
    // picture's pixels in one chunk first, keeping only the ambient records they make (once per
    // renderer; render() calls it). A secondary bounce's records lie all over the scene: without
    // them the first band's chunks would each make their own set (the Cornell box at 512: 5000
    // records where one chunk alone makes 700).
    void warm_up(int threads) const;

  private:
    const Renderer& ren_;
    const View& view_;
    FrameOptions fo_;
    mutable std::atomic<uint64_t> traced_{0};
    std::atomic<int> rows_done_{0};
    mutable uint32_t next_wave_ = 1;                // run_chunks: the next call's first wave
    mutable bool warm_ = false;                      // warm_up() has run
    mutable std::atomic<uint64_t> done_before_{0}; // run_chunks: chunks below this key are done
    FrameRecord* record_ = nullptr;
    mutable std::mutex record_mu_;
    // Sources too small for the -ps grid, painted into each chunk once it is sampled (rpict's
    // SmallSourceDrawing).
    SourceDrawing small_sources_;

    // A band's last grid row as it traced it: the pixels traced there, by column.
    struct EdgeRow {
        std::vector<float> rgb;      // 3 per column
        std::vector<uint8_t> traced; // 1 where traced
    };
    // Traces rows r0..r1 (rlast: the band's lower grid row) and columns [x0, x1) with the -ps
    // plan; xend is the chunk's right grid column (x1 - 1 or x1). top: the band above's last
    // row (null for the first band), bottom: this band's. out: rows r0..r1, x0..x1-1. With a
    // record: traced (rows r0..r1, xres each) flags the pixels traced, and cells gets the cells.
    void render_chunk(int r0, int r1, int rlast, int x0, int x1, int xend, const EdgeRow* top, EdgeRow* bottom,
                      std::vector<float>& out, uint8_t* traced = nullptr, std::vector<GridCell>* cells = nullptr) const;
};

} // namespace rt
