// guide.h: guide images: reading an edge map or importance image of any format as one value per
// pixel (the image formats themselves are image_file.h's).
#pragma once
#include "rtrace_core/image_file.h"
#include "rtrace_core/sampling_plan.h"

#include <string>
#include <vector>

namespace rt {

// Reads a guide: any picture as read_image_plane reads it. Throws rt::Error naming the file.
Guide read_guide(const std::string& path);

} // namespace rt
