// image_file.h: images of any format: read as one value per pixel, written from floats. Radiance
// pictures and the PNM family are handled here; every other format goes through the qsr_oiio
// module (OpenImageIO), loaded on first use.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace rt {

// One value per pixel, row 0 at the top.
struct ImagePlane {
    int width = 0, height = 0;
    std::vector<float> v; // width * height
};

// Reads a picture: Radiance pictures (any orientation) and the PNM family (PGM, PPM: ASCII or
// binary, 8 or 16 bits; PFM) here; every other format OpenImageIO reads (PNG, TIFF, OpenEXR,
// JPEG, ...: 8-bit, 16-bit, half or float, one channel or several) through the qsr_oiio module.
// Integer formats are scaled to [0, 1]; each pixel's value is the largest of its colour channels
// (alpha and depth left out), so a grey, RGB or RGBA map reads the same. NaNs read as 0. Throws
// rt::Error naming the file and `what` it was to be ("path: cannot read guide").
ImagePlane read_image_plane(const std::string& path, const std::string& what = "image");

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

// What an image written through OpenImageIO records besides its pixels.
struct ImageMeta {
    std::vector<std::string> channel_names; // empty: OIIO's defaults
    std::vector<std::pair<std::string, std::string>> attributes; // "Software", "ImageDescription"...
    double pixel_aspect = 0;                                     // 0: not recorded
};

// Writes through the qsr_oiio module whatever the name says (for writers that have written their
// own formats already), via a temporary renamed into place. Throws rt::Error.
void write_oiio_image(const std::string& path, int width, int height, int channels,
                      const float* data, PixelType type, const ImageMeta& meta);

} // namespace rt
