// image_file.cpp: pictures of any format as one plane of values, and images written in any format:
// Radiance and PNM here, other formats through the qsr_oiio module (image_oiio.h), opened only
// when such a file comes along, so that no tool pays OpenImageIO's start-up unless it needs it.
#include "rtrace_core/image_file.h"

#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/scene_lexer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace rt {
namespace {

std::string lower_extension(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

float clean(float v) { return std::isnan(v) ? 0.0f : v; }

// An image in memory as the readers give it.
struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> data;
    std::vector<bool> colour; // per channel: counts toward the guide value
};

// PNM header words, with # comments.
bool pnm_word(std::istream& in, std::string& w) {
    w.clear();
    int c;
    while ((c = in.get()) != EOF) {
        if (c == '#') {
            while ((c = in.get()) != EOF && c != '\n') {}
            continue;
        }
        if (std::isspace(c)) {
            if (!w.empty()) return true;
            continue;
        }
        w += static_cast<char>(c);
    }
    return !w.empty();
}

bool pnm_int(std::istream& in, long& v) {
    std::string w;
    if (!pnm_word(in, w)) return false;
    char* end = nullptr;
    v = std::strtol(w.c_str(), &end, 10);
    return *end == '\0' && v > 0 && v <= 1 << 30;
}

// P2 P3 P5 P6 (maxval up to 65535) and PFM (Pf grey, PF colour; rows bottom up; the scale's
// sign gives the byte order). Returns false for anything else (P1, P4, P7: left to OIIO).
bool read_pnm(const std::string& path, Image& img) {
    std::ifstream in(path, std::ios::binary);
    char m[2] = {0, 0};
    in.read(m, 2);
    if (in.gcount() != 2 || m[0] != 'P') return false;
    const char k = m[1];
    const bool pfm = k == 'f' || k == 'F';
    if (!pfm && k != '2' && k != '3' && k != '5' && k != '6') return false;
    auto bad = [&](const std::string& why) { return Error(ErrorKind::User, path + ": bad " + (pfm ? "PFM" : "PNM") + " file (" + why + ")"); };
    long w = 0, h = 0;
    if (!pnm_int(in, w) || !pnm_int(in, h)) throw bad("size");
    if (static_cast<double>(w) * h > 1e9) throw bad("size");
    img.width = static_cast<int>(w), img.height = static_cast<int>(h);
    img.channels = (k == '3' || k == '6' || k == 'F') ? 3 : 1;
    img.colour.assign(img.channels, true);
    const size_t n = static_cast<size_t>(w) * h * img.channels;
    img.data.resize(n);
    if (pfm) {
        std::string s;
        if (!pnm_word(in, s)) throw bad("scale");
        const double scale = std::strtod(s.c_str(), nullptr);
        if (scale == 0 || !std::isfinite(scale)) throw bad("scale");
        std::vector<unsigned char> raw(n * 4);
        in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
        if (static_cast<size_t>(in.gcount()) != raw.size()) throw bad("truncated");
        const bool little = scale < 0;
        const size_t row = static_cast<size_t>(w) * img.channels;
        for (long r = 0; r < h; ++r) // PFM stores the bottom row first
            for (size_t i = 0; i < row; ++i) {
                const unsigned char* b = &raw[4 * (static_cast<size_t>(h - 1 - r) * row + i)];
                uint32_t u = little ? (b[0] | b[1] << 8 | b[2] << 16 | static_cast<uint32_t>(b[3]) << 24)
                                    : (b[3] | b[2] << 8 | b[1] << 16 | static_cast<uint32_t>(b[0]) << 24);
                float f;
                std::memcpy(&f, &u, 4);
                img.data[static_cast<size_t>(r) * row + i] = f;
            }
        return true;
    }
    long maxval = 0;
    if (!pnm_int(in, maxval) || maxval > 65535) throw bad("maximum value");
    const double inv = 1.0 / maxval;
    if (k == '2' || k == '3') {
        for (size_t i = 0; i < n; ++i) {
            long v = 0;
            std::string word;
            if (!pnm_word(in, word)) throw bad("truncated");
            v = std::strtol(word.c_str(), nullptr, 10);
            img.data[i] = static_cast<float>(std::min(v, maxval) * inv);
        }
        return true;
    }
    const size_t bytes = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> raw(n * bytes);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<size_t>(in.gcount()) != raw.size()) throw bad("truncated");
    for (size_t i = 0; i < n; ++i) {
        const long v = bytes == 2 ? (raw[2 * i] << 8 | raw[2 * i + 1]) : raw[i];
        img.data[i] = static_cast<float>(std::min(v, maxval) * inv);
    }
    return true;
}

bool is_radiance(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    char m[2] = {0, 0};
    f.read(m, 2);
    return f.gcount() == 2 && m[0] == '#' && m[1] == '?';
}

enum class Native { None, Radiance, Pgm, Pfm };

Native native_writer(const std::string& path) {
    const std::string e = lower_extension(path);
    if (e == "hdr" || e == "pic" || e == "rgbe") return Native::Radiance;
    if (e == "pgm" || e == "ppm" || e == "pnm") return Native::Pgm;
    if (e == "pfm") return Native::Pfm;
    return Native::None;
}

void write_native(Native kind, const std::string& path, int w, int h, int nch, const std::vector<float>& data,
                  const std::string& software, PixelType type) {
    auto value = [&](size_t px, int c) { return data[px * nch + std::min(c, nch - 1)]; };
    const size_t npx = static_cast<size_t>(w) * h;
    if (kind == Native::Radiance) {
        Picture p;
        p.width = w, p.height = h;
        p.rgb.resize(3 * npx);
        for (size_t i = 0; i < npx; ++i)
            for (int c = 0; c < 3; ++c) p.rgb[3 * i + c] = std::max(0.0f, clean(value(i, nch >= 3 ? c : 0)));
        if (!software.empty()) p.header.lines.push_back(software);
        std::ofstream out(path, std::ios::binary);
        write_picture(out, p);
        out.flush();
        if (!out) throw system_error(path + ": cannot write image");
        return;
    }
    const int outc = nch >= 3 ? 3 : 1;
    std::ofstream out(path, std::ios::binary);
    if (kind == Native::Pfm) {
        out << (outc == 3 ? "PF" : "Pf") << "\n" << w << " " << h << "\n-1\n";
        std::vector<float> row(static_cast<size_t>(w) * outc);
        for (int r = h - 1; r >= 0; --r) {
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < outc; ++c) row[static_cast<size_t>(x) * outc + c] = value(static_cast<size_t>(r) * w + x, c);
            out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * 4));
        }
    } else {
        const bool wide = type == PixelType::UInt16;
        const int maxval = wide ? 65535 : 255;
        out << (outc == 3 ? "P6" : "P5") << "\n";
        if (!software.empty()) out << "# " << software << "\n";
        out << w << " " << h << "\n" << maxval << "\n";
        std::vector<unsigned char> row(static_cast<size_t>(w) * outc * (wide ? 2 : 1));
        for (int r = 0; r < h; ++r) {
            size_t k = 0;
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < outc; ++c) {
                    const float f = std::min(1.0f, std::max(0.0f, clean(value(static_cast<size_t>(r) * w + x, c))));
                    const long v = std::lround(f * maxval);
                    if (wide) row[k++] = static_cast<unsigned char>(v >> 8);
                    row[k++] = static_cast<unsigned char>(v & 255);
                }
            out.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size()));
        }
    }
    out.flush();
    if (!out) throw system_error(path + ": cannot write image");
}

// Writes tmp through the qsr_oiio module in the format path's name asks for.
void write_with_oiio(const std::string& path, const std::string& tmp, int width, int height,
                     int channels, const float* data, PixelType type, int alpha,
                     const ImageMeta& meta) {
    std::string why;
    if (!write_oiio_file(tmp, width, height, channels, data, type, alpha, meta, why))
        throw Error(ErrorKind::System, path + ": cannot write image (" + why + ")");
}

} // namespace

ImagePlane read_image_plane(const std::string& path, const std::string& what) {
    if (!file_exists(path)) throw system_error(path + ": cannot open " + what);
    ImagePlane g;
    if (is_radiance(path)) {
        Picture p = read_picture_file(path);
        g.width = p.width, g.height = p.height;
        g.v.resize(static_cast<size_t>(p.width) * p.height);
        for (size_t i = 0; i < g.v.size(); ++i)
            g.v[i] = clean(std::max({p.rgb[3 * i], p.rgb[3 * i + 1], p.rgb[3 * i + 2]}));
        return g;
    }
    Image img;
    if (!read_pnm(path, img)) {
        OiioImage q;
        std::string err;
        if (!read_oiio_image(path, q, err))
            throw Error(ErrorKind::User, path + ": cannot read " + what + (!err.empty() ? " (" + err + ")" : ""));
        img.width = q.width, img.height = q.height, img.channels = q.channels;
        img.data = std::move(q.data);
        img.colour.assign(img.channels, true);
        for (int c : {q.alpha, q.z})
            if (c >= 0 && c < img.channels) img.colour[c] = false;
        if (std::none_of(img.colour.begin(), img.colour.end(), [](bool b) { return b; }))
            img.colour.assign(img.channels, true);
    }
    g.width = img.width, g.height = img.height;
    g.v.resize(static_cast<size_t>(g.width) * g.height);
    for (size_t i = 0; i < g.v.size(); ++i) {
        float v = -INFINITY;
        for (int c = 0; c < img.channels; ++c)
            if (img.colour[c]) v = std::max(v, clean(img.data[i * img.channels + c]));
        g.v[i] = v;
    }
    return g;
}

void write_oiio_image(const std::string& path, int width, int height, int channels,
                      const float* data, PixelType type, const ImageMeta& meta) {
    OutputFile file(path);
    write_with_oiio(path, file.temp_path(), width, height, channels, data, type, -1, meta);
    file.commit();
}

void check_image_name(const std::string& path) {
    if (native_writer(path) != Native::None) return;
    std::string why;
    if (!oiio_writable(path, why)) throw Error(ErrorKind::User, path + ": " + why);
}

void write_image_file(const std::string& path, int width, int height, int channels,
                      const std::vector<float>& data, const std::string& software,
                      const ImageWriteOptions& o) {
    if (file_exists(path)) throw Error(ErrorKind::User, path + ": exists (never overwritten)");
    if (data.size() != static_cast<size_t>(width) * height * channels)
        throw Error(ErrorKind::Internal, path + ": image data of the wrong size");
    const Native kind = native_writer(path);
    if (kind == Native::None) check_image_name(path); // a user's error, before any file is made
    // Display values: linear ones sRGB-encoded where the file stores integers.
    const bool display = kind == Native::Pgm || (kind == Native::None && (o.type == PixelType::UInt8 ||
                                                                          o.type == PixelType::UInt16));
    const bool encode = o.encode_srgb && display;
    std::vector<float> encoded;
    if (encode) {
        encoded = data;
        for (float& v : encoded) v = srgb_encode(v);
    }
    const std::vector<float>& px = encode ? encoded : data;
    OutputFile file(path); // the temporary keeps the extension: the format goes by it
    const std::string& tmp = file.temp_path();
    if (kind != Native::None) {
        write_native(kind, tmp, width, height, channels, px, software, o.type);
    } else {
        ImageMeta meta;
        meta.channel_names = o.channel_names;
        if (o.encode_srgb) meta.attributes.push_back({"oiio:ColorSpace", encode ? "sRGB" : "Linear"});
        if (!o.description.empty()) meta.attributes.push_back({"ImageDescription", o.description});
        if (!software.empty()) meta.attributes.push_back({"Software", software});
        write_with_oiio(path, tmp, width, height, channels, px.data(), o.type, o.alpha, meta);
    }
    file.commit(false); // a file that appeared meanwhile is still never replaced
}

} // namespace rt
