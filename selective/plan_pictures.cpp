// plan_pictures.cpp: the quadtree (or block) outlines and the traced pixels of a plan.
#include "selective/plan_pictures.h"

#include <algorithm>

namespace qsr {

std::vector<float> quadtree_picture(const Plan& plan) {
    const int W = plan.width, H = plan.height;
    std::vector<float> img(static_cast<size_t>(W) * H, 0.0f);
    auto set = [&](int x, int r) {
        if (x >= 0 && x < W && r >= 0 && r < H) img[static_cast<size_t>(r) * W + x] = 1.0f;
    };
    // A rectangle's outline, closed ranges of columns and rows.
    auto outline = [&](int x0, int r0, int x1, int r1) {
        for (int x = x0; x <= x1; ++x) set(x, r0), set(x, r1);
        for (int r = r0; r <= r1; ++r) set(x0, r), set(x1, r);
    };
    if (plan.mode == Mode::Quadtree) {
        // Each leaf draws its top and left sides; the picture's right and bottom close the grid.
        for (const auto& l : plan.leaves) {
            for (int x = l.x; x < l.x + l.w; ++x) set(x, l.row);
            for (int r = l.row; r < l.row + l.h; ++r) set(l.x, r);
        }
        outline(0, 0, W - 1, H - 1);
    } else if (plan.interpolated()) {
        for (const auto& c : plan.adaptive.cells) outline(c.xa, c.ra, c.xb, c.rb);
        for (size_t i = 0; i < img.size(); ++i)
            if (plan.adaptive.traced[i]) img[i] = 1.0f;
    } else {
        std::fill(img.begin(), img.end(), 1.0f);
    }
    return img;
}

std::vector<float> samples_picture(const Plan& plan) {
    std::vector<float> img(plan.sampled.size());
    for (size_t i = 0; i < img.size(); ++i) img[i] = plan.sampled[i] ? 1.0f : 0.0f;
    return img;
}

void write_plan_pictures(const SelectiveOptions& o, const Plan& plan, const std::string& software) {
    if (!o.quadtree_image.empty())
        rt::write_image_file(o.quadtree_image, plan.width, plan.height, 1, quadtree_picture(plan), software);
    if (!o.samples_image.empty())
        rt::write_image_file(o.samples_image, plan.width, plan.height, 1, samples_picture(plan), software);
}

} // namespace qsr
