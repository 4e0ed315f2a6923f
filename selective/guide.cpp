// guide.cpp: guide images: any picture read as one value per pixel (image_file.h).
#include "selective/guide.h"

#include <algorithm>
#include <utility>

namespace rt {

Guide read_guide(const std::string& path) {
    ImagePlane p = read_image_plane(path, "guide");
    Guide g;
    g.width = p.width, g.height = p.height;
    g.v = std::move(p.v);
    g.nonfinite = p.nonfinite;
    return g;
}

GuideRows::GuideRows(const std::string& path) : rows_(std::make_unique<ImageRows>(path, "guide")) {
    width_ = rows_->width(), height_ = rows_->height();
}

GuideRows::GuideRows(std::unique_ptr<ImageRows> rows) : rows_(std::move(rows)) {
    width_ = rows_->width(), height_ = rows_->height();
}

GuideRows::GuideRows(Guide whole) : whole_(std::move(whole)) { width_ = whole_.width, height_ = whole_.height; }

Guide GuideRows::band(int r0, int r1) {
    Guide g;
    g.width = width_;
    g.height = r1 - r0;
    g.v.resize(static_cast<size_t>(width_) * g.height);
    if (rows_)
        rows_->read(r0, r1, g.v.data());
    else
        std::copy(whole_.v.begin() + static_cast<std::ptrdiff_t>(r0) * width_,
                  whole_.v.begin() + static_cast<std::ptrdiff_t>(r1) * width_, g.v.begin());
    return g;
}

void GuideRows::scan() {
    constexpr int kRows = 64;
    for (int r = 0; r < height_; r += kRows) band(r, std::min(height_, r + kRows));
}

} // namespace rt
