// refine.cpp: the quadtree split where neighbouring leaves' samples differ (qsrpict -Ed).
#include "selective/refine.h"

#include <algorithm>

namespace qsr {

void refine_plan(const rt::FrameRenderer& frame, Plan& plan, double contrast, int min_leaf, double pj,
                 uint64_t frame_seed, int threads, SampleHook* hook) {
    const int W = plan.width, H = plan.height;
    std::vector<float> rgb(3 * static_cast<size_t>(W) * H, 0.0f);
    // The plan as it is, anchors first: exactly what render_plan would trace.
    render_plan(frame, plan, threads, 0, [&](int r, const float* row, const uint8_t*) {
        std::copy(row, row + 3 * static_cast<size_t>(W), &rgb[3 * static_cast<size_t>(r) * W]);
    }, nullptr, nullptr, hook);
    plan.refined_samples = 0;
    plan.refine_passes = 0;
    if (plan.mode == Mode::Quadtree && contrast > 0) {
        std::vector<rt::Leaf> leaves = plan.leaves;
        std::vector<int32_t> owner(static_cast<size_t>(W) * H);
        for (;;) {
            // Each leaf's sample pixel, and which leaf covers each pixel.
            std::vector<size_t> at(leaves.size());
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                rt::Sample s = rt::leaf_sample(l, H, pj, frame_seed);
                at[i] = static_cast<size_t>(s.row) * W + s.x;
                for (int r = l.row; r < l.row + l.h; ++r)
                    std::fill(&owner[static_cast<size_t>(r) * W + l.x], &owner[static_cast<size_t>(r) * W + l.x + l.w],
                              static_cast<int32_t>(i));
            }
            std::vector<uint8_t> split(leaves.size(), 0);
            auto differs = [&](size_t i, int32_t j) {
                return j >= 0 && static_cast<size_t>(j) != i &&
                       rt::bigdiff(&rgb[3 * at[i]], &rgb[3 * at[static_cast<size_t>(j)]], contrast);
            };
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                if (std::max(l.w, l.h) <= min_leaf) continue;
                bool d = false;
                for (int x = l.x; x < l.x + l.w && !d; ++x)
                    d = (l.row > 0 && differs(i, owner[static_cast<size_t>(l.row - 1) * W + x])) ||
                        (l.row + l.h < H && differs(i, owner[static_cast<size_t>(l.row + l.h) * W + x]));
                for (int r = l.row; r < l.row + l.h && !d; ++r)
                    d = (l.x > 0 && differs(i, owner[static_cast<size_t>(r) * W + l.x - 1])) ||
                        (l.x + l.w < W && differs(i, owner[static_cast<size_t>(r) * W + l.x + l.w]));
                split[i] = d;
            }
            std::vector<rt::Leaf> next;
            std::vector<rt::Sample> fresh;
            next.reserve(leaves.size());
            for (size_t i = 0; i < leaves.size(); ++i) {
                const rt::Leaf& l = leaves[i];
                if (!split[i]) {
                    next.push_back(l);
                    continue;
                }
                const int hw = (l.w + 1) / 2, hh = (l.h + 1) / 2;
                for (int q = 0; q < 4; ++q) {
                    rt::Leaf c{l.x + (q & 1 ? hw : 0), l.row + (q & 2 ? hh : 0), q & 1 ? l.w - hw : hw,
                               q & 2 ? l.h - hh : hh};
                    if (c.w <= 0 || c.h <= 0) continue;
                    next.push_back(c);
                    rt::Sample s = rt::leaf_sample(c, H, pj, frame_seed);
                    uint8_t& m = plan.sampled[static_cast<size_t>(s.row) * W + s.x];
                    if (!m) fresh.push_back(s), m = 1; // a pixel already traced keeps its value
                }
            }
            if (fresh.empty() && next.size() == leaves.size()) break;
            leaves = std::move(next);
            ++plan.refine_passes;
            std::sort(fresh.begin(), fresh.end(), [](const rt::Sample& a, const rt::Sample& b) {
                return a.row != b.row ? a.row < b.row : a.x < b.x;
            });
            trace_samples(frame, fresh, W, H, threads, hook, rgb);
            plan.refined_samples += fresh.size();
        }
        // The refined plan: its leaves and every sampled pixel, in units as make_plan puts them.
        plan.leaves = std::move(leaves);
        std::vector<rt::Sample> all;
        for (int r = 0; r < H; ++r)
            for (int x = 0; x < W; ++x)
                if (plan.sampled[static_cast<size_t>(r) * W + x])
                    all.push_back(rt::pixel_sample(x, r, H, pj, frame_seed));
        distribute(plan, std::move(all));
    }
    plan.traced_rgb = std::move(rgb);
}

} // namespace qsr
