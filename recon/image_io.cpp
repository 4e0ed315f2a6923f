// image_io.cpp: picture input/output for recon's tools (RGBE through rtrace_core, the rest and
// G-buffers through the core's OpenImageIO module, image_oiio.h).
#include "recon/image_io.h"

#include "recon/nconv.h"
#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"
#include "rtrace_core/output_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace rt::recon {

namespace {

// The file through OpenImageIO; a missing one is a system error, as opening it would say.
OiioImage read_with_oiio(const std::string& path, const char* what) {
    if (!file_exists(path))
        throw Error(ErrorKind::System, path + ": cannot open: " + std::strerror(ENOENT));
    OiioImage img;
    std::string why;
    if (!read_oiio_image(path, img, why))
        throw user_error(path + ": cannot read " + what + (why.empty() ? "" : ": " + why));
    return img;
}

} // namespace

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
    const OiioImage in = read_with_oiio(path, "picture");
    img.width = in.width;
    img.height = in.height;
    img.hdr = in.is_float;
    const int nc = in.channels;
    img.rgb.resize(3 * static_cast<size_t>(img.width) * img.height);
    for (size_t i = 0; i < static_cast<size_t>(img.width) * img.height; ++i)
        for (int k = 0; k < 3; ++k)
            img.rgb[3 * i + k] = in.data[i * nc + std::min(k, nc - 1)];
    return img;
}

GBuffer read_gbuffer(const std::string& path) {
    const OiioImage in = read_with_oiio(path, "G-buffer");
    GBuffer g;
    g.width = in.width;
    g.height = in.height;
    // The named channels, interleaved, if the file has them all.
    auto fetch = [&](std::initializer_list<const char*> names, std::vector<float>& dst) {
        std::vector<size_t> idx;
        for (const char* n : names) {
            auto it = std::find(in.channel_names.begin(), in.channel_names.end(), n);
            if (it == in.channel_names.end()) return;
            idx.push_back(static_cast<size_t>(it - in.channel_names.begin()));
        }
        const size_t n = static_cast<size_t>(g.width) * g.height;
        dst.resize(n * idx.size());
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < idx.size(); ++c)
                dst[i * idx.size() + c] = in.data[i * in.channels + idx[c]];
    };
    fetch({"Z"}, g.depth);
    fetch({"N.X", "N.Y", "N.Z"}, g.normal);
    fetch({"id"}, g.id);
    fetch({"albedo.R", "albedo.G", "albedo.B"}, g.albedo);
    if (g.depth.empty() && g.normal.empty() && g.id.empty() && g.albedo.empty())
        throw user_error(path + ": not a G-buffer (none of the channels Z, N.X N.Y N.Z, id, "
                                "albedo.R albedo.G albedo.B)");
    return g;
}

ImageWriteOptions write_options(const std::string& path, int channels, bool encode_srgb,
                                const std::string& description) {
    ImageWriteOptions o;
    o.type = is_display_format(path) ? PixelType::UInt8 : PixelType::Float;
    o.encode_srgb = encode_srgb;
    o.description = description;
    if (channels == 1) o.channel_names = {"Y"};
    return o;
}

} // namespace rt::recon
