// guide.h: guide images: reading an edge map or importance image of any format as one value per
// pixel (the image formats themselves are image_file.h's).
#pragma once
#include "rtrace_core/image_file.h"

#include <memory>
#include <string>
#include <vector>

namespace rt {

// A guide (edge map, importance image) reduced to one value per pixel; row 0 is the top row, as
// in a picture file. Values are compared with a threshold: "an edge" is a value above it.
struct Guide {
    int width = 0, height = 0;
    std::vector<float> v; // width * height
    // Pixels that were NaN or infinite in the file: read as 0 (no edge), for the tool to warn of.
    size_t nonfinite = 0;
    float at(int x, int row) const { return v[static_cast<size_t>(row) * width + x]; }
};

// Reads a guide: any picture as read_image_plane reads it (non-finite values as 0, counted in
// nonfinite). Throws rt::Error naming the file.
Guide read_guide(const std::string& path);

// A guide handed out a band of rows at a time, so that a plan can be made band by band in the
// memory of a few bands: read from its file as the bands are asked for (ImageRows: the values
// read_guide reads, pixel for pixel), from a temporary file (the traced guide, -Eg) or held whole.
class GuideRows {
  public:
    explicit GuideRows(const std::string& path);
    explicit GuideRows(Guide whole);
    explicit GuideRows(std::unique_ptr<ImageRows> rows); // a plane made elsewhere (-Eg)
    int width() const { return width_; }
    int height() const { return height_; }
    // Rows [r0, r1) as a guide of their own (its row 0 is row r0).
    Guide band(int r0, int r1);
    // Reads every row once, a band at a time (for the file's errors and non-finite pixels).
    void scan();
    // The file's errors now: a Radiance picture cut short is found only by reading it through
    // (scan); every other guide was checked through as it was opened.
    void check() {
        if (rows_ && rows_->checked_by_reading()) scan();
    }
    // As Guide::nonfinite, once every row has been asked for.
    size_t nonfinite() const { return rows_ ? rows_->nonfinite() : whole_.nonfinite; }

  private:
    std::unique_ptr<ImageRows> rows_;
    Guide whole_;
    int width_ = 0, height_ = 0;
};

} // namespace rt
