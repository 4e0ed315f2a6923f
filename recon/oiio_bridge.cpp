// oiio_bridge.cpp: recon's uses of OpenImageIO (push-pull, G-buffers, other formats, Yee). Built
// into `recon` and, alone, into the module librecon_oiio.so that nconv loads on demand; so it
// uses nothing from rtrace_core but its headers.
#include "recon/oiio_api.h"

#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>


namespace rt::recon {

namespace {

using namespace OIIO;

std::vector<float> push_pull(const Picture& p, int threads) {
    ImageSpec spec(p.width, p.height, 4, TypeDesc::FLOAT);
    spec.alpha_channel = 3;
    ImageBuf src(spec);
    std::vector<float> px(4 * static_cast<size_t>(p.width) * p.height, 0.0f);
    for (size_t i = 0; i < p.sampled.size(); ++i) {
        if (!p.sampled[i]) continue;
        for (int k = 0; k < 3; ++k)
            px[4 * i + k] = std::max(0.0f, p.rgb[3 * i + k]);
        px[4 * i + 3] = 1.0f;
    }
    src.set_pixels(src.roi(), TypeDesc::FLOAT, px.data());
    ImageBuf dst = ImageBufAlgo::fillholes_pushpull(src, {}, threads);
    if (dst.has_error()) throw Error(ErrorKind::Internal, "fillholes_pushpull: " + dst.geterror());
    std::vector<float> out(3 * static_cast<size_t>(p.width) * p.height);
    dst.get_pixels(ROI(0, p.width, 0, p.height, 0, 1, 0, 3), TypeDesc::FLOAT, out.data());
    return out;
}

GBuffer read_gbuffer(const std::string& path) {
    if (!file_exists(path))
        throw Error(ErrorKind::System, path + ": cannot open: " + std::strerror(ENOENT));
    ImageBuf buf(path);
    if (!buf.read(0, 0, true, TypeDesc::FLOAT))
        throw user_error(path + ": cannot read G-buffer: " + buf.geterror());
    const ImageSpec& spec = buf.spec();
    GBuffer g;
    g.width = spec.width;
    g.height = spec.height;
    auto fetch = [&](std::initializer_list<const char*> names, std::vector<float>& dst) {
        std::vector<int> idx;
        for (const char* n : names)
            idx.push_back(spec.channelindex(n));
        for (int i : idx)
            if (i < 0) return;
        const size_t n = static_cast<size_t>(g.width) * g.height;
        dst.resize(n * idx.size());
        std::vector<float> tmp(n);
        for (size_t c = 0; c < idx.size(); ++c) {
            buf.get_pixels(ROI(spec.x, spec.x + spec.width, spec.y, spec.y + spec.height, 0, 1,
                               idx[c], idx[c] + 1),
                           TypeDesc::FLOAT, tmp.data());
            for (size_t i = 0; i < n; ++i)
                dst[i * idx.size() + c] = tmp[i];
        }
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

Image read_image(const std::string& path) {
    if (!file_exists(path))
        throw Error(ErrorKind::System, path + ": cannot open: " + std::strerror(ENOENT));
    auto in = ImageInput::open(path);
    if (!in) {
        std::string err = OIIO::geterror();
        throw user_error(path + ": cannot read picture" + (err.empty() ? "" : ": " + err));
    }
    const ImageSpec& spec = in->spec();
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.hdr = spec.format.basetype == TypeDesc::FLOAT || spec.format.basetype == TypeDesc::HALF ||
              spec.format.basetype == TypeDesc::DOUBLE;
    const int nc = spec.nchannels;
    std::vector<float> all(static_cast<size_t>(img.width) * img.height * nc);
    if (!in->read_image(0, 0, 0, nc, TypeDesc::FLOAT, all.data()))
        throw user_error(path + ": cannot read picture: " + in->geterror());
    in->close();
    img.rgb.resize(3 * static_cast<size_t>(img.width) * img.height);
    for (size_t i = 0; i < static_cast<size_t>(img.width) * img.height; ++i)
        for (int k = 0; k < 3; ++k)
            img.rgb[3 * i + k] = all[i * nc + std::min(k, nc - 1)];
    return img;
}

void write_image_file(const std::string& path, int width, int height, int channels,
                      const float* pixels, bool encode_srgb, const std::string& description,
                      const std::string& software) {
    auto out = ImageOutput::create(path);
    if (!out) throw user_error(path + ": no image format for this file name: " + OIIO::geterror());
    const bool display = is_display_format(path);
    ImageSpec spec(width, height, channels, display ? TypeDesc::UINT8 : TypeDesc::FLOAT);
    if (channels == 1) spec.channelnames = {"Y"};
    spec.attribute("oiio:ColorSpace", display && encode_srgb ? "sRGB" : "Linear");
    if (!description.empty()) spec.attribute("ImageDescription", description);
    if (!software.empty()) spec.attribute("Software", software);
    std::vector<float> buf(pixels, pixels + static_cast<size_t>(width) * height * channels);
    if (display && encode_srgb)
        for (float& v : buf)
            v = srgb_encode(v);
    // The plugin is chosen from the real name; the temporary only has to be in the same place.
    OutputFile file(path);
    const std::string& tmp = file.temp_path();
    if (!out->open(tmp, spec))
        throw Error(ErrorKind::System, path + ": cannot create: " + out->geterror());
    bool ok = out->write_image(TypeDesc::FLOAT, buf.data());
    std::string err = ok ? "" : out->geterror();
    ok = out->close() && ok;
    if (!ok) throw Error(ErrorKind::System, path + ": write error: " + err);
    file.commit();
}

long yee_failures(const Image& t, const Image& r, double luminance, double fov, int threads) {
    ImageSpec spec(r.width, r.height, 3, TypeDesc::FLOAT);
    ImageBuf a(spec), b(spec);
    // Reference first, as `idiff -p reference test` passes them.
    a.set_pixels(a.roi(), TypeDesc::FLOAT, r.rgb.data());
    b.set_pixels(b.roi(), TypeDesc::FLOAT, t.rgb.data());
    ImageBufAlgo::CompareResults res;
    return ImageBufAlgo::compare_Yee(a, b, res, static_cast<float>(luminance),
                                     static_cast<float>(fov), {}, threads);
}

const OiioApi kApi = {push_pull, read_gbuffer, read_image, write_image_file, yee_failures};

} // namespace

} // namespace rt::recon

extern "C" const rt::recon::OiioApi* recon_oiio_api_v1() {
    return &rt::recon::kApi;
}
