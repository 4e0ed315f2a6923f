// image_file.cpp: pictures of any format as one plane of values, and images written in any format:
// Radiance and PNM here, other formats through the qsr_oiio module (image_oiio.h), opened only
// when such a file comes along, so that no tool pays OpenImageIO's start-up unless it needs it.
#include "rtrace_core/image_file.h"

#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/spill_file.h"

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

// A PNM or PFM header as read_pnm and ImageRows read it.
struct PnmHead {
    char kind = 0;
    bool pfm = false;
    long width = 0, height = 0, maxval = 0;
    int channels = 1;
    double scale = 1;
    std::streamoff data = 0; // where the pixels start
};

// P2 P3 P5 P6 (maxval up to 65535) and PFM (Pf grey, PF colour); false for anything else (P1,
// P4, P7: left to OIIO). Throws for a damaged header, or one of more than max_pixels pixels (a
// damaged size, where the whole picture is to be read into memory).
bool read_pnm_head(std::istream& in, const std::string& path, PnmHead& h, double max_pixels = 1e9) {
    char m[2] = {0, 0};
    in.read(m, 2);
    if (in.gcount() != 2 || m[0] != 'P') return false;
    const char k = m[1];
    h.kind = k;
    h.pfm = k == 'f' || k == 'F';
    if (!h.pfm && k != '2' && k != '3' && k != '5' && k != '6') return false;
    auto bad = [&](const std::string& why) { return Error(ErrorKind::User, path + ": bad " + (h.pfm ? "PFM" : "PNM") + " file (" + why + ")"); };
    if (!pnm_int(in, h.width) || !pnm_int(in, h.height)) throw bad("size");
    if (static_cast<double>(h.width) * h.height > max_pixels) throw bad("size");
    h.channels = (k == '3' || k == '6' || k == 'F') ? 3 : 1;
    if (h.pfm) {
        std::string s;
        if (!pnm_word(in, s)) throw bad("scale");
        h.scale = std::strtod(s.c_str(), nullptr);
        if (h.scale == 0 || !std::isfinite(h.scale)) throw bad("scale");
    } else if (!pnm_int(in, h.maxval) || h.maxval > 65535) {
        throw bad("maximum value");
    }
    h.data = in.tellg();
    return true;
}

// A PFM sample, in the byte order its scale's sign gives.
float pfm_value(const unsigned char* b, bool little) {
    const uint32_t u = little ? (b[0] | b[1] << 8 | b[2] << 16 | static_cast<uint32_t>(b[3]) << 24)
                              : (b[3] | b[2] << 8 | b[1] << 16 | static_cast<uint32_t>(b[0]) << 24);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// P2 P3 P5 P6 and PFM (rows bottom up) whole. Returns false for anything else.
bool read_pnm(const std::string& path, Image& img) {
    std::ifstream in(path, std::ios::binary);
    PnmHead head;
    if (!read_pnm_head(in, path, head)) return false;
    const char k = head.kind;
    const bool pfm = head.pfm;
    auto bad = [&](const std::string& why) { return Error(ErrorKind::User, path + ": bad " + (pfm ? "PFM" : "PNM") + " file (" + why + ")"); };
    const long w = head.width, h = head.height;
    img.width = static_cast<int>(w), img.height = static_cast<int>(h);
    img.channels = head.channels;
    img.colour.assign(img.channels, true);
    const size_t n = static_cast<size_t>(w) * h * img.channels;
    img.data.resize(n);
    if (pfm) {
        std::vector<unsigned char> raw(n * 4);
        in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
        if (static_cast<size_t>(in.gcount()) != raw.size()) throw bad("truncated");
        const bool little = head.scale < 0;
        const size_t row = static_cast<size_t>(w) * img.channels;
        for (long r = 0; r < h; ++r) // PFM stores the bottom row first
            for (size_t i = 0; i < row; ++i)
                img.data[static_cast<size_t>(r) * row + i] = pfm_value(&raw[4 * (static_cast<size_t>(h - 1 - r) * row + i)], little);
        return true;
    }
    const long maxval = head.maxval;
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
        bool finite = true;
        for (int c = 0; c < img.channels; ++c)
            if (img.colour[c]) {
                const float x = img.data[i * img.channels + c];
                finite = finite && std::isfinite(x);
                v = std::max(v, std::isfinite(x) ? x : 0.0f);
            }
        g.nonfinite += !finite;
        g.v[i] = v;
    }
    return g;
}

ImageRows::ImageRows(const std::string& path, const std::string& what) : path_(path), what_(what) {
    if (!file_exists(path)) throw system_error(path + ": cannot open " + what);
    if (is_radiance(path)) {
        open_radiance();
        if (kind_ == Kind::Memory) turn_radiance();
    } else {
        in_.open(path, std::ios::binary);
        PnmHead h;
        // Read in bands, a guide may be larger than memory: its size is checked against the
        // file's instead (below).
        const bool pnm = in_ && read_pnm_head(in_, path, h, 1e15);
        if (pnm && (h.kind == '2' || h.kind == '3')) {
            read_ascii(h.width, h.height, h.channels, h.maxval);
        } else if (!pnm) {
            read_oiio();
        } else {
            channels_ = h.channels;
            pfm_ = h.pfm;
            little_ = h.scale < 0;
            maxval_ = h.maxval;
            bytes_ = pfm_ ? 4 : maxval_ > 255 ? 2 : 1;
            data_ = h.data;
            width_ = static_cast<int>(h.width), height_ = static_cast<int>(h.height);
            struct stat st;
            const double need = static_cast<double>(data_) + static_cast<double>(bytes_) * channels_ * width_ * height_;
            // A short file is refused as read_pnm refuses it, at once (not read whole first).
            if (data_ < 0 || ::stat(path.c_str(), &st) != 0) throw system_error(path + ": cannot read " + what);
            if (static_cast<double>(st.st_size) < need)
                throw Error(ErrorKind::User, path + ": bad " + (pfm_ ? "PFM" : "PNM") + " file (truncated)");
            kind_ = Kind::Pnm;
            // Every integer's value, computed as read_pnm computes it.
            if (!pfm_) {
                const double inv = 1.0 / maxval_;
                lut_.resize(bytes_ == 2 ? 65536 : 256);
                for (size_t u = 0; u < lut_.size(); ++u)
                    lut_[u] = static_cast<float>(std::min(static_cast<long>(u), maxval_) * inv);
            }
        }
    }
    if (kind_ == Kind::Spill) return;
    if (kind_ == Kind::Memory) { // every other picture, read whole (or refused with its error)
        in_.close();
        pic_.reset();
        plane_ = read_image_plane(path, what);
        width_ = plane_.width, height_ = plane_.height;
        nonfinite_ = plane_.nonfinite;
        return;
    }
    counted_.assign(static_cast<size_t>(height_), false);
}

// ASCII PGM/PPM: read once, as read_pnm reads them, into a plane of floats on file.
void ImageRows::read_ascii(long w, long h, int channels, long maxval) {
    auto bad = [&](const std::string& why) { return Error(ErrorKind::User, path_ + ": bad PNM file (" + why + ")"); };
    const double inv = 1.0 / maxval;
    auto spill = std::make_unique<SpillFile>(what_ + "'s rows");
    std::vector<float> row(static_cast<size_t>(w));
    std::string word;
    for (long r = 0; r < h; ++r) {
        for (long x = 0; x < w; ++x) {
            float v = -INFINITY;
            for (int c = 0; c < channels; ++c) {
                if (!pnm_word(in_, word)) throw bad("truncated");
                const long u = std::strtol(word.c_str(), nullptr, 10);
                v = std::max(v, static_cast<float>(std::min(u, maxval) * inv));
            }
            row[static_cast<size_t>(x)] = v;
        }
        spill->append(row.data(), row.size() * sizeof(float));
    }
    in_.close();
    kind_ = Kind::Spill;
    width_ = static_cast<int>(w), height_ = static_cast<int>(h);
    spill_ = std::move(spill);
}

// A Radiance picture in another orientation (its scanlines columns, or bottom up, or right to
// left): turned once into a plane of floats on file, in row order, as read_picture places it.
void ImageRows::turn_radiance() {
    std::ifstream in;
    open_picture_file(in, path_);
    std::unique_ptr<PictureReader> pic;
    try {
        pic = std::make_unique<PictureReader>(in, path_, true);
    } catch (const Error&) {
        return; // a damaged header: read_picture's to judge
    }
    const int W = pic->width(), H = pic->height();
    const double npix = static_cast<double>(W) * H;
    struct stat st;
    const std::streamoff at = in.tellg();
    const double data = ::stat(path_.c_str(), &st) == 0 && at >= 0 ? static_cast<double>(st.st_size - at) : 0.0;
    if (npix > static_cast<double>(1LL << 31) || 12.0 * npix > 200.0 * data + 64.0 * (1 << 20)) return;
    const PictureReader::Order o = pic->order();
    const int n = pic->scans(), len = pic->scan_length();
    auto spill = std::make_unique<SpillFile>(what_ + "'s rows");
    // Scanlines across (rows) go straight to their row; scanlines down (columns) are gathered a
    // block of columns at a time, some 4 million values, and written row by row.
    const int block = o.y_major ? 1 : std::max(1, std::min(n, static_cast<int>((1 << 22) / std::max(1, len))));
    std::vector<float> rgb(3 * static_cast<size_t>(len)), out(static_cast<size_t>(block) * len);
    for (int s0 = 0; s0 < n; s0 += block) {
        const int s1 = std::min(n, s0 + block);
        for (int s = s0; s < s1; ++s) {
            if (!pic->read_row(rgb.data()))
                throw user_error(path_ + ": truncated picture: " + std::to_string(s) + " of " + std::to_string(n) + " scanlines");
            for (int i = 0; i < len; ++i) {
                const float v = clean(std::max({rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]}));
                if (o.y_major) { // a row: x from the left
                    out[static_cast<size_t>(o.minor_dec ? W - 1 - i : i)] = v;
                } else { // a column: its rows from the top, the block's columns left to right
                    const int x = o.major_dec ? W - 1 - s : s, row = o.minor_dec ? i : H - 1 - i;
                    const int x0 = o.major_dec ? W - s1 : s0;
                    out[static_cast<size_t>(row) * (s1 - s0) + (x - x0)] = v;
                }
            }
            if (o.y_major) {
                const int row = o.major_dec ? s : H - 1 - s;
                spill->write(static_cast<uint64_t>(row) * W * sizeof(float), out.data(), static_cast<size_t>(W) * sizeof(float));
            }
        }
        if (!o.y_major) {
            const int x0 = o.major_dec ? W - s1 : s0, k = s1 - s0;
            for (int row = 0; row < H; ++row)
                spill->write((static_cast<uint64_t>(row) * W + x0) * sizeof(float), &out[static_cast<size_t>(row) * k],
                             static_cast<size_t>(k) * sizeof(float));
        }
    }
    kind_ = Kind::Spill;
    width_ = W, height_ = H;
    spill_ = std::move(spill);
}

// Any other format OpenImageIO reads: a band of rows at a time (a tiled file's row of tiles) into a
// plane of floats on file, each pixel as read_image_plane takes it. A file OpenImageIO cannot read
// so is read whole (or refused with its error).
void ImageRows::read_oiio() {
    in_.close();
    OiioRows rows;
    OiioImage info;
    std::string why;
    if (!rows.open(path_, info, why)) return;
    std::vector<bool> colour(static_cast<size_t>(info.channels), true);
    for (int c : {info.alpha, info.z})
        if (c >= 0 && c < info.channels) colour[static_cast<size_t>(c)] = false;
    if (std::none_of(colour.begin(), colour.end(), [](bool b) { return b; })) colour.assign(colour.size(), true);
    const int W = info.width, H = info.height, nch = info.channels, band = rows.band();
    auto spill = std::make_unique<SpillFile>(what_ + "'s rows");
    std::vector<float> data(static_cast<size_t>(band) * W * nch), v(static_cast<size_t>(band) * W);
    size_t nonfinite = 0;
    for (int y0 = 0; y0 < H; y0 += band) {
        const int y1 = std::min(H, y0 + band);
        if (!rows.read(y0, y1, data.data(), why))
            throw Error(ErrorKind::User, path_ + ": cannot read " + what_ + (!why.empty() ? " (" + why + ")" : ""));
        const size_t npx = static_cast<size_t>(y1 - y0) * W;
        for (size_t i = 0; i < npx; ++i) {
            float m = -INFINITY;
            bool finite = true;
            for (int c = 0; c < nch; ++c)
                if (colour[static_cast<size_t>(c)]) {
                    const float x = data[i * nch + c];
                    finite = finite && std::isfinite(x);
                    m = std::max(m, std::isfinite(x) ? x : 0.0f);
                }
            nonfinite += !finite;
            v[i] = m;
        }
        spill->append(v.data(), npx * sizeof(float));
    }
    kind_ = Kind::Spill;
    width_ = W, height_ = H;
    nonfinite_ = nonfinite;
    spill_ = std::move(spill);
}

ImageRows::ImageRows(std::unique_ptr<SpillFile> plane, int width, int height, size_t nonfinite)
    : kind_(Kind::Spill), path_("a temporary file"), width_(width), height_(height), nonfinite_(nonfinite),
      spill_(std::move(plane)) {}

ImageRows::~ImageRows() = default;

void ImageRows::open_radiance() {
    pic_.reset();
    in_.close();
    in_.clear();
    open_picture_file(in_, path_);
    try {
        pic_ = std::make_unique<PictureReader>(in_, path_);
    } catch (const Error&) {
        pic_.reset(); // another orientation, or a damaged header: read_picture's to judge
        return;
    }
    // What read_picture refuses (a picture too large, a resolution the data cannot hold) is
    // read whole, to be refused with its error.
    const double npix = static_cast<double>(pic_->width()) * pic_->height();
    struct stat st;
    const std::streamoff at = in_.tellg();
    const double data = ::stat(path_.c_str(), &st) == 0 && at >= 0 ? static_cast<double>(st.st_size - at) : 0.0;
    if (npix > static_cast<double>(1LL << 31) || 12.0 * npix > 200.0 * data + 64.0 * (1 << 20)) {
        pic_.reset();
        return;
    }
    kind_ = Kind::Radiance;
    width_ = pic_->width(), height_ = pic_->height();
    next_ = 0;
    last_ = -1;
    rgb_.resize(3 * static_cast<size_t>(width_));
}

void ImageRows::read(int r0, int r1, float* out) {
    if (r0 < 0 || r1 > height_ || r0 > r1) throw Error(ErrorKind::Internal, path_ + ": rows out of range");
    if (kind_ == Kind::Spill) {
        spill_->read(static_cast<uint64_t>(r0) * width_ * sizeof(float), out,
                     static_cast<size_t>(r1 - r0) * width_ * sizeof(float));
        return;
    }
    if (kind_ == Kind::Memory) {
        std::copy(plane_.v.begin() + static_cast<std::ptrdiff_t>(r0) * width_,
                  plane_.v.begin() + static_cast<std::ptrdiff_t>(r1) * width_, out);
        return;
    }
    for (int r = r0; r < r1; ++r) read_row(r, out + static_cast<size_t>(r - r0) * width_);
}

void ImageRows::read_row(int r, float* out) {
    const bool count = !counted_[static_cast<size_t>(r)];
    counted_[static_cast<size_t>(r)] = true;
    if (kind_ == Kind::Radiance) {
        // The last row read is at hand (bands that share a row); an earlier one means the start again.
        if (r < next_ - 1 || (r == next_ - 1 && last_ != r)) open_radiance();
        for (; next_ <= r; ++next_)
            if (!pic_->read_row(rgb_.data()))
                throw user_error(path_ + ": truncated picture: " + std::to_string(next_) + " of " +
                                 std::to_string(height_) + " scanlines");
        last_ = r;
        for (int x = 0; x < width_; ++x)
            out[x] = clean(std::max({rgb_[3 * x], rgb_[3 * x + 1], rgb_[3 * x + 2]}));
        return;
    }
    // PNM rows top down; PFM stores the bottom row first.
    const size_t n = static_cast<size_t>(width_) * channels_;
    raw_.resize(n * bytes_);
    const long fr = pfm_ ? height_ - 1 - r : r;
    in_.clear();
    in_.seekg(data_ + static_cast<std::streamoff>(fr) * static_cast<std::streamoff>(raw_.size()));
    in_.read(reinterpret_cast<char*>(raw_.data()), static_cast<std::streamsize>(raw_.size()));
    if (static_cast<size_t>(in_.gcount()) != raw_.size())
        throw system_error(path_ + ": cannot read " + what_);
    if (!pfm_ && channels_ == 1 && bytes_ == 1) { // 8-bit grey, the usual edge map
        const unsigned char* b = raw_.data();
        const float* lut = lut_.data();
        for (int x = 0; x < width_; ++x) out[x] = lut[b[x]];
        return;
    }
    if (!pfm_) { // integers: each sample's value from the table, the largest of a pixel's
        for (int x = 0; x < width_; ++x) {
            const size_t i = static_cast<size_t>(x) * channels_;
            float v = -INFINITY;
            for (int c = 0; c < channels_; ++c)
                v = std::max(v, lut_[bytes_ == 2 ? (raw_[2 * (i + c)] << 8 | raw_[2 * (i + c) + 1]) : raw_[i + c]]);
            out[x] = v;
        }
        return;
    }
    for (int x = 0; x < width_; ++x) {
        float v = -INFINITY;
        bool finite = true;
        for (int c = 0; c < channels_; ++c) {
            const size_t i = static_cast<size_t>(x) * channels_ + c;
            const float f = pfm_value(&raw_[4 * i], little_);
            finite = finite && std::isfinite(f);
            v = std::max(v, std::isfinite(f) ? f : 0.0f);
        }
        if (count) nonfinite_ += !finite;
        out[x] = v;
    }
}

void write_image_rows(const std::string& path, ImageRows& rows, const std::string& software) {
    const int w = rows.width(), h = rows.height();
    const Native kind = native_writer(path);
    if (w <= 0 || h <= 0) { // nothing to stream
        std::vector<float> v;
        write_image_file(path, w, h, 1, v, software);
        return;
    }
    if (file_exists(path)) throw Error(ErrorKind::User, path + ": exists (never overwritten)");
    constexpr int kBand = 64;
    std::vector<float> band(static_cast<size_t>(w) * kBand);
    if (kind == Native::None) { // through OpenImageIO as write_image_file writes it, a band at a time
        check_image_name(path);
        OutputFile file(path);
        ImageMeta meta;
        if (!software.empty()) meta.attributes.push_back({"Software", software});
        OiioWriter out;
        std::string why;
        bool ok = out.open(file.temp_path(), w, h, 1, PixelType::Auto, -1, meta, why);
        for (int r0 = 0; ok && r0 < h; r0 += kBand) {
            const int r1 = std::min(h, r0 + kBand);
            rows.read(r0, r1, band.data());
            ok = out.write(r0, r1, band.data(), why);
        }
        if (!ok || !out.close(why)) throw Error(ErrorKind::System, path + ": cannot write image (" + why + ")");
        file.commit(false);
        return;
    }
    // write_native's arithmetic, a band at a time.
    OutputFile file(path);
    {
        std::ofstream out(file.temp_path(), std::ios::binary);
        if (kind == Native::Radiance) {
            PictureHeader head;
            if (!software.empty()) head.lines.push_back(software);
            PictureWriter pw(out, head, w, h);
            std::vector<float> rgb(3 * static_cast<size_t>(w));
            for (int r0 = 0; r0 < h; r0 += kBand) {
                const int r1 = std::min(h, r0 + kBand);
                rows.read(r0, r1, band.data());
                for (int r = r0; r < r1; ++r) {
                    for (int x = 0; x < w; ++x)
                        rgb[3 * x] = rgb[3 * x + 1] = rgb[3 * x + 2] = std::max(0.0f, clean(band[static_cast<size_t>(r - r0) * w + x]));
                    pw.write_row(rgb.data());
                }
            }
        } else if (kind == Native::Pfm) { // the bottom row first
            out << "Pf\n" << w << " " << h << "\n-1\n";
            for (int r1 = h; r1 > 0; r1 -= kBand) {
                const int r0 = std::max(0, r1 - kBand);
                rows.read(r0, r1, band.data());
                for (int r = r1 - 1; r >= r0; --r)
                    out.write(reinterpret_cast<const char*>(&band[static_cast<size_t>(r - r0) * w]),
                              static_cast<std::streamsize>(w) * 4);
            }
        } else {
            out << "P5\n";
            if (!software.empty()) out << "# " << software << "\n";
            out << w << " " << h << "\n255\n";
            std::vector<unsigned char> line(static_cast<size_t>(w));
            for (int r0 = 0; r0 < h; r0 += kBand) {
                const int r1 = std::min(h, r0 + kBand);
                rows.read(r0, r1, band.data());
                for (int r = r0; r < r1; ++r) {
                    for (int x = 0; x < w; ++x) {
                        const float f = std::min(1.0f, std::max(0.0f, clean(band[static_cast<size_t>(r - r0) * w + x])));
                        line[x] = static_cast<unsigned char>(std::lround(f * 255) & 255);
                    }
                    out.write(reinterpret_cast<const char*>(line.data()), static_cast<std::streamsize>(w));
                }
            }
        }
        out.flush();
        if (!out) throw system_error(path + ": cannot write image");
    }
    file.commit(false);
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
