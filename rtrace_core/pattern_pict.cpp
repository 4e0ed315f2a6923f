// pattern_pict.cpp: pictures for colorpict and mixpict, as stock's getpict() holds them: three
// 2-D grids (red, green, blue; y major, the bottom row first) whose shorter side spans 0..1 and
// whose longer side spans the picture's aspect (pixel aspect included), interpolated as data.
#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/picture.h"

#include <cmath>
#include <cstdlib>
#include <fstream>

namespace rt {

namespace {

// Integer formats hold display values: sRGB's decoding (IEC 61966-2-1) to linear, as a Radiance
// user's ra_tiff or ra_ppm would have done before stock could read the picture.
float srgb_decode(float v) {
    if (!(v > 0.0f)) return 0.0f;
    if (v <= 0.04045f) return v / 12.92f;
    return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

bool is_radiance_picture(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[2] = {0, 0};
    in.read(magic, 2);
    return in && magic[0] == '#' && magic[1] == '?';
}

// The product of the picture's PIXASPECT= lines (1 if none), as stock's headaspect().
double pixel_aspect(const PictureHeader& h) {
    double a = 1;
    for (const std::string& l : h.lines)
        if (l.compare(0, 10, "PIXASPECT=") == 0) a *= std::atof(l.c_str() + 10);
    return a;
}

} // namespace

const std::vector<std::shared_ptr<const cal::DataFile>>&
PatternSet::picture(const std::string& name) {
    auto it = pictures_.find(name);
    if (it != pictures_.end()) return it->second;
    std::string path = files_.path().find(name);
    if (path.empty()) throw Error(ErrorKind::System, "cannot find picture file \"" + name + "\"");
    int w = 0, h = 0;
    double aspect = 1;
    std::vector<float> rgb; // 3 per pixel, row 0 at the top
    if (is_radiance_picture(path)) {
        Picture p = read_picture_file(path);
        w = p.width, h = p.height, aspect = pixel_aspect(p.header);
        rgb = std::move(p.rgb);
    } else {
        OiioImage img;
        std::string why;
        if (!read_oiio_image(path, img, why))
            throw Error(ErrorKind::User, "cannot read picture file \"" + path + "\"" +
                                             (why.empty() ? "" : " (" + why + ")"));
        w = img.width, h = img.height;
        rgb.resize(3 * static_cast<std::size_t>(w) * h);
        const int nc = img.channels;
        for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
            for (int k = 0; k < 3; ++k) {
                float v = img.data[i * nc + (nc >= 3 ? k : 0)];
                v = img.is_float ? v : srgb_decode(v);
                rgb[3 * i + k] = std::isfinite(v) ? v : 0.0f;
            }
    }
    if (!(aspect > 1e-6)) throw Error(ErrorKind::User, path + ": bad PIXASPECT");
    if (w < 2 || h < 2)
        throw Error(ErrorKind::User, path + ": a picture pattern needs at least 2x2 pixels (" +
                                         std::to_string(w) + "x" + std::to_string(h) + ")");
    // Stock's extents: the shorter side (in view units) spans 1.
    double ysiz = 1, xsiz = 1;
    if (w <= h * aspect)
        ysiz = aspect * h / w;
    else
        xsiz = static_cast<double>(w) / h / aspect;
    std::vector<std::shared_ptr<const cal::DataFile>> channels;
    for (int k = 0; k < 3; ++k) {
        std::vector<float> v(static_cast<std::size_t>(w) * h);
        for (int j = 0; j < h; ++j) // data row j is the picture's row j from the bottom
            for (int x = 0; x < w; ++x)
                v[static_cast<std::size_t>(j) * w + x] =
                    rgb[3 * (static_cast<std::size_t>(h - 1 - j) * w + x) + k];
        channels.push_back(std::make_shared<const cal::DataFile>(
            cal::DataFile::grid(name, {{0, ysiz, h}, {0, xsiz, w}}, std::move(v))));
    }
    return pictures_.emplace(name, std::move(channels)).first->second;
}

} // namespace rt
