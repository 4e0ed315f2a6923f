// outputs.cpp: picture, edge map and G-buffer writers: Radiance RGBE through the core, OpenEXR
// through OpenEXR, PNG through libpng, every other format through the core's OpenImageIO module.
#include "snapshot/outputs.h"

#include "rtrace_core/error.h"
#include "rtrace_core/image_file.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/scene_lexer.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <thread>
#include <unistd.h>

namespace rt {
namespace snap {
namespace {

std::string extension(const std::string& path) {
    auto slash = path.rfind('/');
    auto dot = path.rfind('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (auto& c : e)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

std::string software() {
    return std::string("qsr snapshot ") + QSR_VERSION;
}

PictureHeader radiance_header(const OutputInfo& info) {
    PictureHeader h;
    h.lines.push_back(info.command);
    h.lines.push_back("SOFTWARE= " + software());
    h.lines.push_back("VIEW=" + info.view);
    if (std::fabs(info.pixel_aspect - 1) > 1e-9) {
        char buf[64];
        std::snprintf(buf, sizeof(buf), "PIXASPECT= %f", info.pixel_aspect);
        h.lines.push_back(buf);
    }
    // OpenImageIO 2.4's RGBE reader reads header lines in 128-byte pieces and takes a piece that
    // is only a newline for the end of the header: keep lines off multiples of 128.
    for (auto& l : h.lines)
        if (!l.empty() && l.size() % 128 == 0) l += ' ';
    return h;
}

Picture to_picture(const std::vector<float>& rgb, int w, int h, const OutputInfo& info) {
    Picture p;
    p.width = w;
    p.height = h;
    p.rgb = rgb;
    p.header = radiance_header(info);
    return p;
}

// One channel of an EXR file: its name, and where its float values lie (`stride` floats apart,
// rows of `width * stride`).
struct ExrChannel {
    std::string name;
    const float* data;
    size_t stride;
};

void write_exr(const std::string& path, const std::vector<ExrChannel>& channels, int w, int h,
               const OutputInfo& info, bool zip) {
    OutputFile out(path);
    const std::string& tmp = out.temp_path();
    try {
        // Threads only pay for compression: uncompressed lines are copies, and starting the pool
        // costs more than they would save.
        Imf::setGlobalThreadCount(
            zip ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : 0);
        Imf::Header hdr(w, h);
        hdr.compression() = zip ? Imf::ZIP_COMPRESSION : Imf::NO_COMPRESSION;
        hdr.pixelAspectRatio() = static_cast<float>(info.pixel_aspect);
        hdr.insert("command", Imf::StringAttribute(info.command));
        hdr.insert("view", Imf::StringAttribute(info.view));
        hdr.insert("Software", Imf::StringAttribute(software()));
        Imf::FrameBuffer fb;
        for (const auto& c : channels) {
            hdr.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
            fb.insert(c.name, Imf::Slice(Imf::FLOAT,
                                         const_cast<char*>(reinterpret_cast<const char*>(c.data)),
                                         sizeof(float) * c.stride, sizeof(float) * c.stride * w));
        }
        Imf::OutputFile file(tmp.c_str(), hdr);
        file.setFrameBuffer(fb);
        file.writePixels(h);
    } catch (const std::exception& e) {
        throw Error(ErrorKind::System, "cannot write \"" + path + "\": " + e.what());
    }
    out.commit();
}

void write_exr(const std::string& path, const std::vector<float>& px, int w, int h,
               const std::vector<std::string>& names, const OutputInfo& info, bool zip) {
    std::vector<ExrChannel> channels;
    for (size_t c = 0; c < names.size(); ++c)
        channels.push_back({names[c], px.data() + c, names.size()});
    write_exr(path, channels, w, h, info, zip);
}

void write_png(const std::string& path, const std::vector<float>& px, int w, int h, int nch,
               const OutputInfo& info) {
    OutputFile file(path);
    const std::string& tmp = file.temp_path();
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw system_error("cannot write \"" + path + "\"");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop pi = png ? png_create_info_struct(png) : nullptr;
    std::vector<png_byte> row(static_cast<size_t>(w) * nch);
    if (!png || !pi || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &pi);
        std::fclose(f);
        throw Error(ErrorKind::System, "cannot write \"" + path + "\": libpng failed");
    }
    png_init_io(png, f);
    png_set_IHDR(png, pi, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
                 nch == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    std::string soft = software(), desc = info.command + "\nVIEW=" + info.view;
    png_text text[2];
    std::memset(text, 0, sizeof(text));
    text[0].compression = PNG_TEXT_COMPRESSION_NONE;
    text[0].key = const_cast<char*>("Software");
    text[0].text = const_cast<char*>(soft.c_str());
    text[1].compression = PNG_TEXT_COMPRESSION_NONE;
    text[1].key = const_cast<char*>("Description");
    text[1].text = const_cast<char*>(desc.c_str());
    png_set_text(png, pi, text, 2);
    png_write_info(png, pi);
    for (int y = 0; y < h; ++y) {
        for (size_t i = 0; i < row.size(); ++i) {
            float v = px[static_cast<size_t>(y) * row.size() + i];
            row[i] = static_cast<png_byte>(std::lround(std::max(0.f, std::min(1.f, v)) * 255.f));
        }
        png_write_row(png, row.data());
    }
    png_write_end(png, pi);
    png_destroy_write_struct(&png, &pi);
    if (std::fclose(f) != 0) {
        Error e = system_error("cannot write \"" + path + "\"");
        throw e;
    }
    file.commit();
}

// PGM (8-bit, one channel) and PFM (float, one or three channels) are written here: they are the
// cheap guide formats qsrpict reads without OpenImageIO, whose loading alone costs 0.2-0.3 s.
void write_pnm(const std::string& path, const std::vector<float>& px, int w, int h, int nch, bool pfm,
               const OutputInfo& info) {
    OutputFile file(path);
    const std::string& tmp = file.temp_path();
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw system_error("cannot write \"" + tmp + "\"");
    bool ok;
    if (pfm) {
        // PFM: rows bottom to top, little-endian floats (negative scale).
        ok = std::fprintf(f, "%s\n%d %d\n-1.0\n", nch == 1 ? "Pf" : "PF", w, h) > 0;
        for (int r = h - 1; ok && r >= 0; --r)
            ok = std::fwrite(px.data() + static_cast<size_t>(r) * w * nch, sizeof(float),
                             static_cast<size_t>(w) * nch, f) == static_cast<size_t>(w) * nch;
    } else {
        ok = std::fprintf(f, "P5\n# %s\n%d %d\n255\n", info.command.c_str(), w, h) > 0;
        std::vector<unsigned char> row(static_cast<size_t>(w));
        for (int r = 0; ok && r < h; ++r) {
            for (int x = 0; x < w; ++x)
                row[x] = static_cast<unsigned char>(
                    std::lround(std::max(0.f, std::min(1.f, px[static_cast<size_t>(r) * w + x])) * 255.f));
            ok = std::fwrite(row.data(), 1, row.size(), f) == row.size();
        }
    }
    if (std::fclose(f) != 0) ok = false;
    if (!ok) {
        throw system_error("cannot write \"" + path + "\"");
    }
    file.commit();
}

// Writes `px` (float, channels per pixel, top row first) in the format the name says.
void write_image(const std::string& path, const std::vector<float>& px, int w, int h,
                 const std::vector<std::string>& channels, bool uint8, const OutputInfo& info) {
    std::string e = extension(path);
    if (e == "exr" && !uint8) return write_exr(path, px, w, h, channels, info, true);
    if (e == "png" && uint8)
        return write_png(path, px, w, h, static_cast<int>(channels.size()), info);
    if (e == "pgm" && uint8 && channels.size() == 1) return write_pnm(path, px, w, h, 1, false, info);
    if (e == "pfm" && !uint8 && (channels.size() == 1 || channels.size() == 3))
        return write_pnm(path, px, w, h, static_cast<int>(channels.size()), true, info);
    if (e == "png")
        throw user_error("\"" + path +
                         "\": PNG holds no floating-point values (use .exr, .tif or .pfm)");
    ImageMeta meta;
    meta.channel_names = channels;
    meta.attributes = {{"Software", software()},
                       {"ImageDescription", info.command + "\nVIEW=" + info.view},
                       {"command", info.command},
                       {"view", info.view}};
    if (std::fabs(info.pixel_aspect - 1) > 1e-9) meta.pixel_aspect = info.pixel_aspect;
    write_oiio_image(path, w, h, static_cast<int>(channels.size()), px.data(),
                     uint8 ? PixelType::UInt8 : PixelType::Float, meta);
}

} // namespace

bool is_radiance_name(const std::string& path) {
    std::string e = extension(path);
    return e == "hdr" || e == "pic" || e == "rgbe" || e == "unf";
}

bool is_float_format(const std::string& path) {
    std::string e = extension(path);
    return is_radiance_name(path) || e == "exr" || e == "sxr" || e == "pfm" || e == "tif" ||
           e == "tiff" || e == "fits";
}

void write_preview(const std::string& path, const Frame& f, const OutputInfo& info) {
    if (path == "-") {
        write_picture(std::cout, to_picture(f.color, f.width, f.height, info));
        std::cout.flush();
        if (!std::cout) throw system_error("cannot write the preview on standard output");
        return;
    }
    if (is_radiance_name(path)) {
        write_picture_file(path, to_picture(f.color, f.width, f.height, info));
        return;
    }
    std::vector<float> px = f.color;
    bool uint8 = !is_float_format(path);
    if (uint8)
        for (auto& v : px)
            v = std::pow(std::max(v, 0.0f), 1.0f / 2.2f);
    write_image(path, px, f.width, f.height, {"R", "G", "B"}, uint8, info);
}

void write_edge_map(const std::string& path, const std::vector<float>& edges, int w, int h,
                    int bits, const OutputInfo& info) {
    if (bits == 0) bits = is_float_format(path) ? 32 : 8;
    if (is_radiance_name(path)) {
        std::vector<float> rgb(3 * edges.size());
        for (size_t i = 0; i < edges.size(); ++i)
            rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = edges[i];
        write_picture_file(path, to_picture(rgb, w, h, info));
        return;
    }
    write_image(path, edges, w, h, {"Y"}, bits == 8, info);
}

const std::vector<std::string>& gbuffer_channels() {
    static const std::vector<std::string> names = {"Z",  "N.X",      "N.Y",      "N.Z",
                                                   "id", "albedo.R", "albedo.G", "albedo.B"};
    return names;
}

void write_gbuffer(const std::string& path, const Frame& f, const OutputInfo& info, bool zip) {
    if (extension(path) != "exr")
        throw user_error("G-buffer \"" + path + "\" must be an OpenEXR file (.exr)");
    // OpenEXR reads the frame's own arrays; only the ids need a float copy.
    std::vector<float> id(f.id.begin(), f.id.end());
    const auto& names = gbuffer_channels();
    std::vector<ExrChannel> channels = {
        {names[0], f.depth.data(), 1},      {names[1], f.normal.data(), 3},
        {names[2], f.normal.data() + 1, 3}, {names[3], f.normal.data() + 2, 3},
        {names[4], id.data(), 1},           {names[5], f.albedo.data(), 3},
        {names[6], f.albedo.data() + 1, 3}, {names[7], f.albedo.data() + 2, 3}};
    write_exr(path, channels, f.width, f.height, info, zip);
}

} // namespace snap
} // namespace rt
