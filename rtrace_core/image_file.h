// image_file.h: images of any format: read as one value per pixel, written from floats. Radiance
// pictures and the PNM family are handled here; every other format goes through the qsr_oiio
// module (OpenImageIO), loaded on first use.
#pragma once
#include <cmath>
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

// How write_image_file writes: the pixel type (Auto: float where the format has floats, else 8
// bits; PGM/PPM 16 bits with UInt16), the alpha channel (-1: none), and for formats written
// through OpenImageIO the channel names (empty: OIIO's defaults) and an ImageDescription.
// encode_srgb: the values are linear and the file stores display values where it stores integers
// (PGM/PPM, or UInt8/UInt16 given): those are sRGB-encoded first, and tagged sRGB (else Linear).
struct ImageWriteOptions {
    PixelType type = PixelType::Auto;
    int alpha = -1;
    bool encode_srgb = false;
    std::string description;
    std::vector<std::string> channel_names;
};

// Writes an image of `channels` floats per pixel (row 0 at the top) in the format the name's
// extension asks for: .hdr/.pic (Radiance), .pgm/.ppm and .pfm here, anything else through the
// qsr_oiio module. Never replaces an existing file: it is written under a temporary name and
// linked into place only when complete. `software` records the command that made it.
void write_image_file(const std::string& path, int width, int height, int channels,
                      const std::vector<float>& data, const std::string& software,
                      const ImageWriteOptions& options = {});

// sRGB's transfer function (IEC 61966-2-1), linear to display value.
inline float srgb_encode(float c) {
    if (!(c > 0.0f)) return 0.0f;
    if (c <= 0.0031308f) return 12.92f * c;
    return 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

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
