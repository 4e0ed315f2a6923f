// frame.h: rendering a picture: the ray for each pixel (with -pj jitter), rpict's -ps/-pt adaptive
// sampling plan, and the thread pool that hands finished scanlines out in order.
#pragma once
#include "rtrace_core/render.h"
#include "rtrace_core/view.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace rt {

// rpict's bigdiff(): any channel of a differs from b's by more than md relative to the other.
inline bool bigdiff(const float* a, const float* b, double md) {
    for (int i = 0; i < 3; ++i)
        if (a[i] - b[i] > md * b[i] || b[i] - a[i] > md * a[i]) return true;
    return false;
}


struct FrameOptions {
    int xres = 512, yres = 512; // after normaspect()
    double pj = 0.67;
    int ps = 4;
    double pt = 0.05;
    int threads = 1;
    uint64_t seed = 0; // 0 = rpict's -u- (deterministic)
};

// 64-bit mix of pixel coordinates and a seed: the pixel's own random stream.
uint64_t pixel_seed(int x, int y, uint64_t seed);

class FrameRenderer {
  public:
    FrameRenderer(const Renderer& ren, const View& view, const FrameOptions& fo);

    // Traces pixel x (from the left), y (from the bottom) with its jitter; black outside a fisheye.
    Color pixel(int x, int y) const;
    // Traces the ray through image point (px, py) in pixel units with its own random stream.
    Color trace_point(double px, double py, uint64_t seed) const;

    // Renders rows [first_row, yres) (row 0 = top) with the -ps plan and calls emit(row, rgb) for
    // every row in order from the calling thread. `stop` (may be null) aborts between bands.
    void render(int first_row, const std::function<void(int row, const float* rgb)>& emit,
                const std::atomic<bool>* stop = nullptr);
    // Pixels traced so far (each traced once; -ps interpolates the rest).
    uint64_t pixels_traced() const { return traced_.load(); }
    double progress() const { return static_cast<double>(rows_done_.load()) / fo_.yres; }

  private:
    const Renderer& ren_;
    const View& view_;
    FrameOptions fo_;
    mutable std::atomic<uint64_t> traced_{0};
    std::atomic<int> rows_done_{0};

    void render_band(int r0, int r1, int rlast, std::vector<float>& out) const;
};

} // namespace rt
