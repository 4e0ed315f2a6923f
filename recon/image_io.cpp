// image_io.cpp: picture input/output for recon's tools (RGBE through rtrace_core, the rest
// through the OpenImageIO table).
#include "recon/image_io.h"

#include "recon/oiio_api.h"
#include "rtrace_core/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>


namespace rt::recon {

bool is_radiance_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[2] = {0, 0};
    in.read(magic, 2);
    return in.gcount() == 2 && magic[0] == '#' && magic[1] == '?';
}

Image read_image(const std::string& path) {
    Image img;
    if (is_radiance_file(path)) {
        Picture p = read_picture_file(path);
        img.width = p.width;
        img.height = p.height;
        img.hdr = true;
        img.rgb = std::move(p.rgb);
        double e = p.header.exposure();
        if (e > 0.0 && e != 1.0)
            for (float& v : img.rgb)
                v = static_cast<float>(v / e);
        return img;
    }
    return oiio_api().read_image(path);
}

void write_image_file(const std::string& path, int width, int height, int channels,
                      const float* pixels, bool encode_srgb, const std::string& description,
                      const std::string& software) {
    oiio_api().write_image_file(path, width, height, channels, pixels, encode_srgb, description,
                                software);
}

} // namespace rt::recon
