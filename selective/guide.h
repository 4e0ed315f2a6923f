// guide.h: guide images: reading an edge map or importance image of any format as one value per
// pixel (the image formats themselves are image_file.h's).
#pragma once
#include "rtrace_core/image_file.h"

#include <string>
#include <vector>

namespace rt {

// A guide (edge map, importance image) reduced to one value per pixel; row 0 is the top row, as
// in a picture file. Values are compared with a threshold: "an edge" is a value above it.
struct Guide {
    int width = 0, height = 0;
    std::vector<float> v; // width * height
    float at(int x, int row) const { return v[static_cast<size_t>(row) * width + x]; }
};

// Reads a guide: any picture as read_image_plane reads it. Throws rt::Error naming the file.
Guide read_guide(const std::string& path);

} // namespace rt
