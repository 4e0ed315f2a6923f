// guide.cpp: guide images: any picture read as one value per pixel (image_file.h).
#include "selective/guide.h"

#include <utility>

namespace rt {

Guide read_guide(const std::string& path) {
    ImagePlane p = read_image_plane(path, "guide");
    Guide g;
    g.width = p.width, g.height = p.height;
    g.v = std::move(p.v);
    return g;
}

} // namespace rt
