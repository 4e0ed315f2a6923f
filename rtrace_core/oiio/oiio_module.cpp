// oiio_module.cpp: the qsr_oiio module: images read and written through OpenImageIO (see oiio_module.h).
#include "oiio_module.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <cstring>
#include <string>
#include <vector>

namespace {

int fail(char* err, size_t errlen, const std::string& what) {
    if (err && errlen) {
        std::strncpy(err, what.c_str(), errlen - 1);
        err[errlen - 1] = '\0';
    }
    return -1;
}

} // namespace

extern "C" {

int qsr_oiio_abi(void) { return QSR_OIIO_ABI; }

// What qsr_oiio_read and qsr_oiio_open_rows tell of an image besides its pixels.
int describe(const OIIO::ImageSpec& spec, QsrImage* out, char* err, size_t errlen) {
    out->width = spec.width, out->height = spec.height, out->nchannels = spec.nchannels;
    out->alpha = spec.alpha_channel, out->z = spec.z_channel;
    const OIIO::TypeDesc::BASETYPE b = static_cast<OIIO::TypeDesc::BASETYPE>(spec.format.basetype);
    out->is_float = b == OIIO::TypeDesc::FLOAT || b == OIIO::TypeDesc::HALF || b == OIIO::TypeDesc::DOUBLE;
    out->channel_names = static_cast<char**>(std::calloc(spec.nchannels, sizeof(char*)));
    if (!out->channel_names) return fail(err, errlen, "out of memory");
    for (int c = 0; c < spec.nchannels; ++c)
        out->channel_names[c] = strdup(c < static_cast<int>(spec.channelnames.size()) ? spec.channelnames[c].c_str() : "");
    for (int c = 0; c < spec.nchannels && c < static_cast<int>(spec.channelnames.size()); ++c) {
        if (spec.channelnames[c] == "A" && out->alpha < 0) out->alpha = c;
        if (spec.channelnames[c] == "Z" && out->z < 0) out->z = c;
    }
    return 0;
}

int qsr_oiio_read(const char* path, QsrImage* out, char* err, size_t errlen) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return fail(err, errlen, OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return fail(err, errlen, "no pixels");
    const size_t n = static_cast<size_t>(spec.width) * spec.height * spec.nchannels;
    float* data = static_cast<float*>(std::malloc(n * sizeof(float)));
    if (!data) return fail(err, errlen, "out of memory");
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data)) {
        std::free(data);
        return fail(err, errlen, in->geterror());
    }
    if (describe(spec, out, err, errlen) != 0) {
        std::free(data);
        return -1;
    }
    out->data = data;
    in->close();
    return 0;
}

struct QsrImageRows {
    std::unique_ptr<OIIO::ImageInput> in;
};

int qsr_oiio_open_rows(const char* path, QsrImage* info, int* band, QsrImageRows** rows, char* err,
                       size_t errlen) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return fail(err, errlen, OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) return fail(err, errlen, "no pixels");
    if (spec.deep || spec.depth > 1) return fail(err, errlen, "a deep or volume image");
    if (describe(spec, info, err, errlen) != 0) return -1;
    info->data = nullptr;
    // Some 64 rows at a time: a compressed file's blocks (EXR's 16 or 32 scanlines) are decoded
    // once, a tiled file's in whole rows of tiles.
    const int tile = std::max(1, spec.tile_height);
    *band = spec.tile_width > 0 ? tile * std::max(1, 64 / tile) : 64;
    *rows = new QsrImageRows{std::move(in)};
    return 0;
}

int qsr_oiio_read_rows(QsrImageRows* rows, int y0, int y1, float* data, char* err, size_t errlen) {
    OIIO::ImageInput& in = *rows->in;
    const OIIO::ImageSpec& spec = in.spec();
    const bool ok = spec.tile_width > 0
                        ? in.read_tiles(0, 0, spec.x, spec.x + spec.width, spec.y + y0, spec.y + y1, spec.z,
                                        spec.z + std::max(1, spec.depth), 0, spec.nchannels,
                                        OIIO::TypeDesc::FLOAT, data)
                        : in.read_scanlines(0, 0, spec.y + y0, spec.y + y1, spec.z, 0, spec.nchannels,
                                            OIIO::TypeDesc::FLOAT, data);
    return ok ? 0 : fail(err, errlen, in.geterror());
}

void qsr_oiio_close_rows(QsrImageRows* rows) { delete rows; }

void qsr_oiio_free(QsrImage* img) {
    if (!img) return;
    std::free(img->data), img->data = nullptr;
    for (int c = 0; img->channel_names && c < img->nchannels; ++c) std::free(img->channel_names[c]);
    std::free(img->channel_names), img->channel_names = nullptr;
}

int qsr_oiio_writable(const char* path, char* err, size_t errlen) {
    if (!OIIO::ImageOutput::create(path)) return fail(err, errlen, "no image format for this file name");
    return 0;
}

} // extern "C"

namespace {

// An ImageOutput for path, opened with qsr_oiio_write's spec; null with the reason in err.
std::unique_ptr<OIIO::ImageOutput> open_output(const char* path, int width, int height, int nchannels, int type,
                                               int alpha, const QsrImageMeta* meta, char* err, size_t errlen) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        fail(err, errlen, "no image format for this file name");
        return nullptr;
    }
    OIIO::TypeDesc td = OIIO::TypeDesc::UINT8;
    if (type == QSR_PIXEL_UINT16) td = OIIO::TypeDesc::UINT16;
    else if (type == QSR_PIXEL_FLOAT) td = OIIO::TypeDesc::FLOAT;
    if (type == QSR_PIXEL_AUTO) {
        const std::string fmt = out->format_name();
        if (fmt == "openexr" || fmt == "hdr" || fmt == "tiff" || fmt == "fits") td = OIIO::TypeDesc::FLOAT;
    }
    OIIO::ImageSpec spec(width, height, nchannels, td);
    if (alpha >= 0) spec.alpha_channel = alpha;
    if (meta && meta->channel_names) {
        spec.channelnames.clear();
        for (int c = 0; c < nchannels; ++c) spec.channelnames.push_back(meta->channel_names[c]);
        spec.alpha_channel = alpha;
    }
    for (const char* const* a = meta ? meta->attributes : nullptr; a && a[0] && a[1]; a += 2)
        spec.attribute(a[0], a[1]);
    if (meta && meta->pixel_aspect > 0) spec.attribute("PixelAspectRatio", meta->pixel_aspect);
    if (!out->open(path, spec)) {
        fail(err, errlen, out->geterror());
        return nullptr;
    }
    return out;
}

} // namespace

extern "C" {

int qsr_oiio_write(const char* path, int width, int height, int nchannels, const float* data, int type,
                   int alpha, const QsrImageMeta* meta, char* err, size_t errlen) {
    auto out = open_output(path, width, height, nchannels, type, alpha, meta, err, errlen);
    if (!out) return -1;
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data)) {
        std::string why = out->geterror();
        out->close();
        return fail(err, errlen, why);
    }
    if (!out->close()) return fail(err, errlen, out->geterror());
    return 0;
}

struct QsrImageOut {
    std::unique_ptr<OIIO::ImageOutput> out;
    int next = 0; // the first row not yet written
};

int qsr_oiio_open_write(const char* path, int width, int height, int nchannels, int type, int alpha,
                        const QsrImageMeta* meta, QsrImageOut** out, char* err, size_t errlen) {
    auto o = open_output(path, width, height, nchannels, type, alpha, meta, err, errlen);
    if (!o) return -1;
    *out = new QsrImageOut{std::move(o)};
    return 0;
}

int qsr_oiio_write_rows(QsrImageOut* out, int y0, int y1, const float* data, char* err, size_t errlen) {
    OIIO::ImageOutput& o = *out->out;
    const OIIO::ImageSpec& spec = o.spec();
    if (!o.write_scanlines(spec.y + y0, spec.y + y1, spec.z, OIIO::TypeDesc::FLOAT, data))
        return fail(err, errlen, o.geterror());
    out->next = y1;
    return 0;
}

int qsr_oiio_close_write(QsrImageOut* out, char* err, size_t errlen) {
    const bool ok = out->out->close();
    const std::string why = ok ? "" : out->out->geterror();
    delete out;
    return ok ? 0 : fail(err, errlen, why);
}

void qsr_oiio_abandon_write(QsrImageOut* out) {
    if (!out) return;
    // The rest as zeros, so that the format's library closes a whole file quietly (libpng says
    // "No IDATs written" of one cut short), which the caller then removes.
    OIIO::ImageOutput& o = *out->out;
    const OIIO::ImageSpec& spec = o.spec();
    const std::vector<float> zero(static_cast<size_t>(spec.width) * spec.nchannels, 0.0f);
    for (int y = out->next; y < spec.height; ++y)
        if (!o.write_scanline(spec.y + y, spec.z, OIIO::TypeDesc::FLOAT, zero.data())) break;
    o.close();
    delete out;
}

int qsr_oiio_push_pull(int width, int height, const float* rgba, int threads, float* rgb, char* err,
                       size_t errlen) {
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
    spec.alpha_channel = 3;
    OIIO::ImageBuf src(spec);
    src.set_pixels(src.roi(), OIIO::TypeDesc::FLOAT, rgba);
    OIIO::ImageBuf dst = OIIO::ImageBufAlgo::fillholes_pushpull(src, {}, threads);
    if (dst.has_error()) return fail(err, errlen, "fillholes_pushpull: " + dst.geterror());
    dst.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb);
    return 0;
}

int qsr_oiio_yee(int width, int height, const float* reference, const float* test, float luminance,
                 float fov, int threads, long* failures, char* err, size_t errlen) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf a(spec), b(spec);
    a.set_pixels(a.roi(), OIIO::TypeDesc::FLOAT, reference);
    b.set_pixels(b.roi(), OIIO::TypeDesc::FLOAT, test);
    OIIO::ImageBufAlgo::CompareResults res;
    *failures = OIIO::ImageBufAlgo::compare_Yee(a, b, res, luminance, fov, {}, threads);
    if (a.has_error() || b.has_error()) return fail(err, errlen, a.geterror() + b.geterror());
    return 0;
}

} // extern "C"
