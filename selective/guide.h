// guide.h: guide images: reading an edge map or importance image of any format as one value per
// pixel, and writing the sampling plan's pictures (quadtree, sample positions).
#pragma once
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

// Reads a guide. Radiance pictures (any orientation) and the PNM family (PGM, PPM: ASCII or
// binary, 8 or 16 bits; PFM) are read here; every other format OpenImageIO reads (PNG, TIFF,
// OpenEXR, JPEG, ...: 8-bit, 16-bit, half or float, one channel or several) goes through the
// qsr_oiio module, loaded on first use. Integer formats are scaled to [0, 1]; each pixel's value
// is the largest of its colour channels (alpha and depth left out), so a grey, RGB or RGBA edge
// map reads the same. NaNs read as 0. Throws rt::Error naming the file.
Guide read_guide(const std::string& path);

enum class PixelType { Auto, UInt8, UInt16, Float };

// Throws unless an image with this file name can be written (checked before any work).
void check_image_name(const std::string& path);

// Writes an image of `channels` floats per pixel (row 0 at the top) in the format the name's
// extension asks for: .hdr/.pic (Radiance), .pgm/.ppm (8-bit, or 16-bit with PixelType::UInt16)
// and .pfm here, anything else through the qsr_oiio module (Auto: float where the format has
// floats, else 8 bits). `alpha` marks an alpha channel (-1: none). Never replaces an existing
// file: it is written under a temporary name and linked into place only when complete.
// `software` records the command that made it.
void write_image_file(const std::string& path, int width, int height, int channels,
                      const std::vector<float>& data, const std::string& software,
                      PixelType type = PixelType::Auto, int alpha = -1);

} // namespace rt
