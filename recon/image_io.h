// image_io.h: pictures in and out of recon's tools: Radiance RGBE through rtrace_core, every
// other format through the core's OpenImageIO module; outputs are written by the core's
// write_image_file (rtrace_core/image_file.h).
#pragma once
#include "rtrace_core/image_file.h"
#include "rtrace_core/picture.h"

#include <cctype>
#include <cmath>
#include <string>
#include <vector>

namespace rt::recon {

// An RGB picture as a tool compares it. `hdr` says how its numbers are to be read: true for
// linear radiance (float formats: Radiance RGBE, OpenEXR, float TIFF), false for display values
// in [0,1] (8- and 16-bit formats, assumed sRGB-encoded, as FLIP and idiff assume).
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgb; // 3 per pixel, row 0 at the top
    bool hdr = false;
};

// True when the file starts with a Radiance "#?" line.
bool is_radiance_file(const std::string& path);
// Reads any picture: Radiance pictures (divided by their EXPOSURE) or anything OIIO reads (the
// first three channels; one channel is repeated). Throws rt::Error (User) naming the file.
Image read_image(const std::string& path);

// Whether a file name's format stores display values (8-bit PNG, JPEG, ...), so that linear
// values must be sRGB-encoded before writing.
inline bool is_display_format(const std::string& path) {
    size_t dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    for (char& c : ext)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* e : {"png", "jpg", "jpeg", "bmp", "tga", "gif", "ppm", "pnm", "pgm", "webp"})
        if (ext == e) return true;
    return false;
}
// How recon writes an RGB (channels = 3) or grey (channels = 1, channel "Y") picture with
// rt::write_image_file: display formats in 8 bits, sRGB-encoded when `encode_srgb`, others as
// floats; `description` goes in the ImageDescription attribute.
ImageWriteOptions write_options(const std::string& path, int channels, bool encode_srgb,
                                const std::string& description);

// sRGB's transfer function back (IEC 61966-2-1; rt::srgb_encode is the other way).
inline float srgb_decode(float c) {
    if (c <= 0.04045f) return c / 12.92f;
    return std::pow((c + 0.055f) / 1.055f, 2.4f);
}

} // namespace rt::recon
