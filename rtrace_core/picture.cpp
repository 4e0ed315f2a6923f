// picture.cpp: Radiance RGBE picture reader and writer (header, resolution string, flat/old/new
// RLE).
//
// The formats follow Radiance's src/common/color.c, header.c and resolu.c as summarised in
// shared/radiance-notes.md section 4; the code is our own.
#include "rtrace_core/picture.h"

#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/threads.h"

#include <algorithm>
#include <sys/stat.h>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

namespace rt {

namespace {

constexpr int kMinElen = 17;    // Radiance MINELEN: shorter scanlines are written flat
constexpr int kMaxElen = 32767; // Radiance MAXELEN: longer ones too (the length needs 15 bits)
constexpr int kMinRun = 4;      // Radiance MINRUN: shortest run worth a run packet
constexpr int kColxs = 128;     // exponent excess
constexpr size_t kMaxHeaderLine = 65536;
constexpr size_t kMaxHeaderBytes = 16u << 20;

bool starts_with(const std::string& s, const char* prefix) {
    return s.compare(0, std::strlen(prefix), prefix) == 0;
}

// The name of a "NAME=value" line, or "" when the line is not a variable.
std::string var_name(const std::string& line) {
    size_t eq = line.find('=');
    if (eq == std::string::npos || eq == 0) return "";
    for (size_t i = 0; i < eq; ++i) {
        unsigned char c = static_cast<unsigned char>(line[i]);
        if (std::isspace(c)) return "";
    }
    return line.substr(0, eq);
}

std::string var_value(const std::string& line) {
    size_t eq = line.find('=');
    size_t i = eq + 1;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
        ++i;
    return line.substr(i);
}

// Sanitises one channel for encoding: NaN and negatives become 0, +inf the largest float.
inline float clean(float v) {
    if (!(v > 0.0f)) return 0.0f;
    if (v > std::numeric_limits<float>::max()) return std::numeric_limits<float>::max();
    return v;
}

// A byte source over the part of the stream after the header, kept in memory.
struct Bytes {
    const uint8_t* p;
    const uint8_t* end;
    int get() { return p < end ? *p++ : -1; }
    bool has(size_t n) const { return static_cast<size_t>(end - p) >= n; }
};

enum class ScanResult { Ok, Eof, Corrupt };

// Old-style scanline (flat pixels, with (1,1,1,n) repeat markers whose counts stack by 8 bits).
ScanResult read_old_scan(Bytes& in, uint8_t* scan, int start, int len) {
    int shift = 0;
    int j = start;
    while (j < len) {
        if (!in.has(4)) return ScanResult::Eof;
        uint8_t px[4] = {in.p[0], in.p[1], in.p[2], in.p[3]};
        in.p += 4;
        if (px[0] == 1 && px[1] == 1 && px[2] == 1) {
            if (j == 0 || shift > 24) return ScanResult::Corrupt; // nothing to repeat
            long long count = static_cast<long long>(px[3]) << shift;
            const uint8_t* prev = scan + 4 * (j - 1);
            while (count-- > 0 && j < len) {
                std::memcpy(scan + 4 * j, prev, 4);
                ++j;
            }
            shift += 8;
        } else {
            std::memcpy(scan + 4 * j, px, 4);
            ++j;
            shift = 0;
        }
    }
    return ScanResult::Ok;
}

// Any of the three scanline flavours into scan (4*len bytes, file order).
ScanResult read_scan(Bytes& in, uint8_t* scan, int len) {
    if (len < kMinElen || len > kMaxElen) return read_old_scan(in, scan, 0, len);
    if (!in.has(1)) return ScanResult::Eof;
    if (in.p[0] != 2) return read_old_scan(in, scan, 0, len);
    if (!in.has(4)) return ScanResult::Eof;
    if (in.p[1] != 2 || (in.p[2] & 0x80)) {
        // An ordinary pixel that happens to start with 2: an old-style scanline.
        return read_old_scan(in, scan, 0, len);
    }
    if (((in.p[2] << 8) | in.p[3]) != len) return ScanResult::Corrupt;
    in.p += 4;
    for (int c = 0; c < 4; ++c) {
        for (int j = 0; j < len;) {
            int code = in.get();
            if (code < 0) return ScanResult::Eof;
            if (code > 128) {
                code &= 127;
                int val = in.get();
                if (val < 0) return ScanResult::Eof;
                if (j + code > len) return ScanResult::Corrupt;
                for (; code > 0; --code)
                    scan[4 * j++ + c] = static_cast<uint8_t>(val);
            } else {
                if (j + code > len) return ScanResult::Corrupt;
                if (!in.has(static_cast<size_t>(code))) return ScanResult::Eof;
                for (; code > 0; --code)
                    scan[4 * j++ + c] = *in.p++;
            }
        }
    }
    return ScanResult::Ok;
}

// One component plane of a new-style RLE scanline (Radiance's fwritecolrs packet rules).
void encode_plane(const uint8_t* scan, int len, int c, std::string& out) {
    auto at = [&](int i) { return scan[4 * i + c]; };
    int cnt = 0;
    for (int j = 0; j < len; j += cnt) {
        int beg = j;
        for (; beg < len; beg += cnt) {
            for (cnt = 1; cnt < 127 && beg + cnt < len && at(beg + cnt) == at(beg); ++cnt) {
            }
            if (cnt >= kMinRun) break;
        }
        if (beg - j > 1 && beg - j < kMinRun) {
            // A short run just before a long one is cheaper as a run packet.
            int k = j + 1;
            while (k < beg && at(k) == at(j))
                ++k;
            if (k == beg) {
                out.push_back(static_cast<char>(128 + beg - j));
                out.push_back(static_cast<char>(at(j)));
                j = beg;
            }
        }
        while (j < beg) {
            int n = beg - j > 128 ? 128 : beg - j;
            out.push_back(static_cast<char>(n));
            for (; n > 0; --n)
                out.push_back(static_cast<char>(at(j++)));
        }
        if (cnt >= kMinRun) {
            out.push_back(static_cast<char>(128 + cnt));
            out.push_back(static_cast<char>(at(beg)));
        } else {
            cnt = 0;
        }
    }
}

// Reads the rest of a stream into memory in large chunks (pipes included).
std::vector<uint8_t> slurp(std::istream& in) {
    std::vector<uint8_t> data;
    size_t used = 0;
    size_t chunk = 1u << 20;
    for (;;) {
        data.resize(used + chunk);
        in.read(reinterpret_cast<char*>(data.data() + used), static_cast<std::streamsize>(chunk));
        std::streamsize got = in.gcount();
        used += static_cast<size_t>(got);
        if (got < static_cast<std::streamsize>(chunk)) break;
        if (chunk < (64u << 20)) chunk *= 2;
    }
    data.resize(used);
    return data;
}

struct Resolution {
    bool y_major = true;   // scanlines run along X (the usual case)
    bool major_dec = true; // '-' on the major axis
    bool minor_dec = false;
    int nmajor = 0, nminor = 0;
};

bool parse_axis(const std::string& tok, char& axis, bool& dec) {
    if (tok.size() != 2 || (tok[0] != '+' && tok[0] != '-')) return false;
    if (tok[1] != 'X' && tok[1] != 'Y') return false;
    axis = tok[1];
    dec = tok[0] == '-';
    return true;
}

bool parse_count(const std::string& tok, int& n) {
    if (tok.empty() || tok.size() > 9) return false;
    for (char ch : tok)
        if (ch < '0' || ch > '9') return false;
    n = std::atoi(tok.c_str());
    return n > 0;
}

bool parse_resolution(const std::string& line, Resolution& r) {
    std::istringstream ss(line);
    std::string t[4], extra;
    for (auto& s : t)
        if (!(ss >> s)) return false;
    if (ss >> extra) return false;
    char a1, a2;
    if (!parse_axis(t[0], a1, r.major_dec) || !parse_axis(t[2], a2, r.minor_dec)) return false;
    if (a1 == a2) return false;
    if (!parse_count(t[1], r.nmajor) || !parse_count(t[3], r.nminor)) return false;
    r.y_major = a1 == 'Y';
    return true;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Header

std::optional<std::string> PictureHeader::get(const std::string& name) const {
    std::optional<std::string> v;
    for (const auto& line : lines)
        if (var_name(line) == name) v = var_value(line);
    return v;
}

double PictureHeader::exposure() const {
    double e = 1.0;
    for (const auto& line : lines)
        if (var_name(line) == "EXPOSURE") e *= std::atof(var_value(line).c_str());
    return e;
}

std::string PictureHeader::view() const {
    std::string v;
    for (const auto& line : lines) {
        if (var_name(line) != "VIEW") continue;
        std::string opts = var_value(line);
        if (opts.empty()) continue;
        if (!v.empty()) v += ' ';
        v += opts;
    }
    return v;
}

// ---------------------------------------------------------------------------------------------
// RGBE

void rgb_to_rgbe(const float rgb[3], uint8_t out[4]) {
    float r = clean(rgb[0]), g = clean(rgb[1]), b = clean(rgb[2]);
    float m = r > g ? r : g;
    if (b > m) m = b;
    if (m <= 1e-32f) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
    }
    // setcolr: frexp(m) = (f, e) with f in [0.5, 1), and scale = f * 256 / m, which is exactly
    // 2^(8 - e). For a normal float, e is its biased exponent minus 126 (m > 1e-32 is normal).
    uint32_t bits;
    std::memcpy(&bits, &m, sizeof bits);
    int e = static_cast<int>((bits >> 23) & 0xff) - 126;
    if (e + kColxs > 255) { // beyond RGBE's range (only near FLT_MAX): saturate
        out[0] = out[1] = out[2] = out[3] = 255;
        return;
    }
    const double scale = std::ldexp(1.0, 8 - e);
    // Truncation, as setcolr's float-to-byte assignment; the products are exact.
    out[0] = static_cast<uint8_t>(r * scale);
    out[1] = static_cast<uint8_t>(g * scale);
    out[2] = static_cast<uint8_t>(b * scale);
    out[3] = static_cast<uint8_t>(e + kColxs);
}

void rgbe_to_rgb(const uint8_t in[4], float rgb[3]) {
    // colr_color: (byte + 0.5) * 2^(E - 136), E = 0 black; the powers of two are exact doubles.
    static const std::vector<double> scale = [] {
        std::vector<double> t(256);
        for (int e = 0; e < 256; ++e) t[static_cast<size_t>(e)] = std::ldexp(1.0, e - (kColxs + 8));
        return t;
    }();
    if (in[3] == 0) {
        rgb[0] = rgb[1] = rgb[2] = 0.0f;
        return;
    }
    const double f = scale[in[3]];
    rgb[0] = static_cast<float>((in[0] + 0.5) * f);
    rgb[1] = static_cast<float>((in[1] + 0.5) * f);
    rgb[2] = static_cast<float>((in[2] + 0.5) * f);
}

void rgb_to_rgbe_sample(const float rgb[3], uint8_t out[4]) {
    rgb_to_rgbe(rgb, out);
    if ((out[0] | out[1] | out[2] | out[3]) == 0) out[3] = 1;
}

// ---------------------------------------------------------------------------------------------
// Reading

namespace {

// The header and the resolution string: into pic's header and size.
Resolution read_head(std::istream& in, const std::string& name, Picture& pic) {
    // Header: line by line, up to the first empty line.
    std::string line;
    bool first = true;
    size_t header_bytes = 0;
    for (;;) {
        line.clear();
        int ch;
        bool got_newline = false;
        while ((ch = in.get()) != std::char_traits<char>::eof()) {
            if (ch == '\n') {
                got_newline = true;
                break;
            }
            if (first && line.empty() && ch != '#')
                throw user_error(name + ": not a Radiance picture");
            line.push_back(static_cast<char>(ch));
            if (line.size() > kMaxHeaderLine) {
                if (first) throw user_error(name + ": not a Radiance picture");
                throw user_error(name + ": header line too long");
            }
        }
        header_bytes += line.size() + 1;
        if (!got_newline) {
            if (first) throw user_error(name + ": not a Radiance picture");
            throw user_error(name + ": truncated header");
        }
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (first) {
            if (!starts_with(line, "#?")) throw user_error(name + ": not a Radiance picture");
            first = false;
            continue;
        }
        if (line.empty()) break;
        if (header_bytes > kMaxHeaderBytes) throw user_error(name + ": header too long");
        if (starts_with(line, "FORMAT=")) {
            std::string f = line.substr(7);
            while (!f.empty() && (f.front() == ' ' || f.front() == '\t'))
                f.erase(0, 1);
            while (!f.empty() && (f.back() == ' ' || f.back() == '\t'))
                f.pop_back();
            if (f != "32-bit_rle_rgbe" && f != "32-bit_rle_xyze")
                throw user_error(name + ": unsupported picture format \"" + f + "\"");
            pic.header.format = f;
            continue;
        }
        pic.header.lines.push_back(line);
    }

    // Resolution string.
    line.clear();
    {
        int ch;
        while ((ch = in.get()) != std::char_traits<char>::eof() && ch != '\n') {
            line.push_back(static_cast<char>(ch));
            if (line.size() > 256) break;
        }
    }
    Resolution res;
    if (!parse_resolution(line, res)) throw user_error(name + ": bad resolution string");
    if (res.y_major) {
        pic.height = res.nmajor;
        pic.width = res.nminor;
    } else {
        pic.width = res.nmajor;
        pic.height = res.nminor;
    }
    return res;
}

} // namespace

Picture read_picture(std::istream& in, const std::string& name, bool allow_truncated) {
    Picture pic;
    const Resolution res = read_head(in, name, pic);
    if (static_cast<long long>(res.nmajor) * res.nminor > (1LL << 31))
        throw user_error(name + ": picture too large");
    const size_t npix = static_cast<size_t>(pic.width) * pic.height;
    std::vector<uint8_t> data = slurp(in);
    // Run-length data packs at most about 16 pixels per byte: a resolution far beyond what the data
    // can hold is a damaged header, not a reason to allocate gigabytes.
    if (12.0 * npix > 200.0 * data.size() + 64.0 * (1 << 20))
        throw user_error(name + ": resolution " + std::to_string(pic.width) + "x" +
                         std::to_string(pic.height) + " is far too large for the " +
                         std::to_string(data.size()) + " bytes of picture data");
    pic.rgb.assign(3 * npix, 0.0f);
    const bool sparse = pic.header.is_sparse();
    if (sparse) pic.sampled.assign(npix, 0);

    Bytes bytes{data.data(), data.data() + data.size()};
    std::vector<uint8_t> scan(4 * static_cast<size_t>(res.nminor));
    int nscan = 0;
    for (; nscan < res.nmajor; ++nscan) {
        ScanResult r = read_scan(bytes, scan.data(), res.nminor);
        if (r == ScanResult::Corrupt)
            throw user_error(name + ": bad run-length data in scanline " + std::to_string(nscan));
        if (r == ScanResult::Eof) break;
        for (int i = 0; i < res.nminor; ++i) {
            int x, row;
            if (res.y_major) {
                row = res.major_dec ? nscan : pic.height - 1 - nscan;
                x = res.minor_dec ? pic.width - 1 - i : i;
            } else {
                x = res.major_dec ? pic.width - 1 - nscan : nscan;
                row = res.minor_dec ? i : pic.height - 1 - i;
            }
            const uint8_t* p = &scan[4 * static_cast<size_t>(i)];
            size_t idx = static_cast<size_t>(row) * pic.width + x;
            if (sparse) {
                if ((p[0] | p[1] | p[2] | p[3]) == 0) continue; // no sample
                pic.sampled[idx] = 1;
            }
            rgbe_to_rgb(p, &pic.rgb[3 * idx]);
        }
    }
    pic.rows_read = nscan;
    if (nscan < res.nmajor && !allow_truncated)
        throw user_error(name + ": truncated picture: " + std::to_string(nscan) + " of " +
                         std::to_string(res.nmajor) + " scanlines");
    return pic;
}

PictureReader::PictureReader(std::istream& in, const std::string& name) : PictureReader(in, name, false) {}

PictureReader::PictureReader(std::istream& in, const std::string& name, bool any_order) : in_(in), name_(name) {
    Picture head;
    const Resolution res = read_head(in, name, head);
    if (!any_order && (!res.y_major || !res.major_dec || res.minor_dec))
        throw user_error(name + ": scanlines not in the order qsrpict writes (-Y " +
                         std::to_string(head.height) + " +X " + std::to_string(head.width) + ")");
    order_ = Order{res.y_major, res.major_dec, res.minor_dec};
    header_ = std::move(head.header);
    width_ = head.width;
    height_ = head.height;
    sparse_ = header_.is_sparse();
    // The most bytes one scanline can take: new-style RLE, a count byte per 128 literal bytes in
    // each of the four planes; old-style, four bytes a pixel.
    const size_t n = static_cast<size_t>(scan_length());
    max_scan_ = 4 + 4 * (n + n / 128 + 2);
    scan_.resize(4 * n);
}

bool PictureReader::read_row(float* rgb, uint8_t* sampled) {
    if (!read_row_rgbe(scan_.data())) return false;
    for (int x = 0, n = scan_length(); x < n; ++x) {
        const uint8_t* p = &scan_[4 * static_cast<size_t>(x)];
        const bool none = sparse_ && (p[0] | p[1] | p[2] | p[3]) == 0;
        if (sampled) sampled[x] = !none;
        rgbe_to_rgb(p, rgb + 3 * x);
    }
    return true;
}

bool PictureReader::read_row_rgbe(uint8_t* rgbe) {
    if (rows_ >= scans()) return false;
    // Enough bytes in the buffer for any scanline, unless the file ends first.
    if (buf_.size() - pos_ < max_scan_ && !eof_) {
        buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
        pos_ = 0;
        const size_t want = std::max(max_scan_, static_cast<size_t>(1) << 16);
        while (buf_.size() < want && !eof_) {
            const size_t have = buf_.size();
            buf_.resize(want);
            in_.read(reinterpret_cast<char*>(buf_.data() + have), static_cast<std::streamsize>(want - have));
            buf_.resize(have + static_cast<size_t>(in_.gcount()));
            if (!in_) eof_ = true;
        }
    }
    Bytes bytes{buf_.data() + pos_, buf_.data() + buf_.size()};
    const ScanResult r = read_scan(bytes, rgbe, scan_length());
    if (r == ScanResult::Corrupt)
        throw user_error(name_ + ": bad run-length data in scanline " + std::to_string(rows_));
    if (r == ScanResult::Eof) return false; // truncated: the rows so far are what there is
    pos_ = static_cast<size_t>(bytes.p - buf_.data());
    ++rows_;
    return true;
}

void open_picture_file(std::ifstream& in, const std::string& path) {
    // A folder opens as a stream on Linux and fails at the first read: the system's reason.
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
        errno = EISDIR;
        throw system_error(path + ": cannot read");
    }
    in.open(path, std::ios::binary);
    if (!in) throw system_error(path + ": cannot open");
}

Picture read_picture_file(const std::string& path, bool allow_truncated) {
    std::ifstream in;
    open_picture_file(in, path);
    return read_picture(in, path, allow_truncated);
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

std::string header_text(const PictureHeader& header, int width, int height) {
    std::string h = "#?RADIANCE\n";
    for (const auto& line : header.lines) {
        if (starts_with(line, "FORMAT=")) continue; // written once, below
        h += line;
        // OpenImageIO 2.4's RGBE reader loses a header line whose length is a multiple of 128
        // ("no FORMAT specifier found"); one trailing blank keeps such pictures readable there.
        if (!line.empty() && line.size() % 128 == 0) h += ' ';
        h += '\n';
    }
    h += "FORMAT=" + header.format + "\n\n";
    char res[64];
    std::snprintf(res, sizeof res, "-Y %d +X %d\n", height, width);
    h += res;
    return h;
}

// Appends a scanline of RGBE bytes, run-length encoded (new style) where its width allows.
void encode_rgbe(const uint8_t* scan, int width, std::string& out) {
    if (width < kMinElen || width > kMaxElen) {
        out.append(reinterpret_cast<const char*>(scan), 4 * static_cast<size_t>(width));
        return;
    }
    out.push_back(2);
    out.push_back(2);
    out.push_back(static_cast<char>(width >> 8));
    out.push_back(static_cast<char>(width & 255));
    for (int c = 0; c < 4; ++c)
        encode_plane(scan, width, c, out);
}

// Appends one encoded scanline to out; scan is 4*width bytes of scratch. Returns the pixels
// written with a non-finite channel (encoded as 0).
size_t encode_scanline(const float* rgb, const uint8_t* sampled, int width, uint8_t* scan,
                       std::string& out) {
    size_t nonfinite = 0;
    for (int x = 0; x < width; ++x) {
        uint8_t* p = &scan[4 * static_cast<size_t>(x)];
        if (sampled && !sampled[x]) {
            p[0] = p[1] = p[2] = p[3] = 0;
            continue;
        }
        const float* v = rgb + 3 * x;
        float c[3] = {v[0], v[1], v[2]};
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) {
            ++nonfinite;
            for (float& f : c)
                if (!std::isfinite(f)) f = 0.0f;
        }
        if (!sampled)
            rgb_to_rgbe(c, p);
        else
            rgb_to_rgbe_sample(c, p);
    }
    encode_rgbe(scan, width, out);
    return nonfinite;
}

} // namespace

uint64_t zero_nonfinite(Picture& pic) {
    uint64_t n = 0;
    for (size_t i = 0; i + 2 < pic.rgb.size(); i += 3) {
        bool bad = false;
        for (size_t c = i; c < i + 3; ++c)
            if (!std::isfinite(pic.rgb[c])) {
                pic.rgb[c] = 0.0f;
                bad = true;
            }
        n += bad;
    }
    return n;
}

std::string nonfinite_warning(uint64_t n) {
    return std::to_string(n) + " non-finite pixel" + (n == 1 ? "" : "s") +
           " (NaN or infinite values) written as 0";
}

namespace {

} // namespace

PictureWriter::PictureWriter(std::ostream& out, const PictureHeader& header, int width, int height)
    : out_(out), width_(width), height_(height) {
    if (width <= 0 || height <= 0)
        throw Error(ErrorKind::Internal, "PictureWriter: bad size " + std::to_string(width) + "x" +
                                             std::to_string(height));
    std::string h = header_text(header, width, height);
    out_.write(h.data(), static_cast<std::streamsize>(h.size()));
    if (!out_) throw Error(ErrorKind::System, "picture write error");
    scan_.resize(4 * static_cast<size_t>(width));
}

void PictureWriter::write_row(const float* rgb, const uint8_t* sampled) {
    if (rows_ >= height_)
        throw Error(ErrorKind::Internal, "PictureWriter: more rows than the picture's height");
    std::string buf;
    buf.reserve(5 * static_cast<size_t>(width_) + 4);
    nonfinite_ += encode_scanline(rgb, sampled, width_, scan_.data(), buf);
    out_.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (!out_) throw Error(ErrorKind::System, "picture write error");
    ++rows_;
}

void PictureWriter::write_row_rgbe(const uint8_t* rgbe) {
    if (rows_ >= height_)
        throw Error(ErrorKind::Internal, "PictureWriter: more rows than the picture's height");
    std::string buf;
    buf.reserve(5 * static_cast<size_t>(width_) + 4);
    encode_rgbe(rgbe, width_, buf);
    out_.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (!out_) throw Error(ErrorKind::System, "picture write error");
    ++rows_;
}

uint64_t write_picture(std::ostream& out, const Picture& pic) {
    const size_t npix = static_cast<size_t>(pic.width) * pic.height;
    if (pic.rgb.size() != 3 * npix)
        throw Error(ErrorKind::Internal, "write_picture: rgb size does not match the picture size");
    const bool sparse = !pic.sampled.empty();
    if (sparse && pic.sampled.size() != npix)
        throw Error(ErrorKind::Internal, "write_picture: sampled size does not match the picture");
    // The SAMPLED_PIXELS line always tells the truth about what is written.
    PictureHeader h = pic.header;
    std::vector<std::string> kept;
    bool placed = false;
    std::string count_line;
    if (sparse) {
        size_t n = 0;
        for (uint8_t s : pic.sampled)
            n += s != 0;
        count_line = "SAMPLED_PIXELS= " + std::to_string(n);
    }
    for (auto& line : h.lines) {
        if (var_name(line) == "SAMPLED_PIXELS") {
            if (sparse && !placed) kept.push_back(count_line);
            placed = true;
            continue;
        }
        kept.push_back(line);
    }
    if (sparse && !placed) kept.push_back(count_line);
    h.lines = std::move(kept);

    if (pic.width <= 0 || pic.height <= 0)
        throw Error(ErrorKind::Internal, "write_picture: bad size " + std::to_string(pic.width) +
                                             "x" + std::to_string(pic.height));
    std::string text = header_text(h, pic.width, pic.height);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    // Scanlines are encoded independently, so large pictures are encoded by several threads,
    // each a contiguous band of rows, and written in order: the bytes do not depend on the count.
    unsigned hw = std::thread::hardware_concurrency();
    int nthreads = npix < (1u << 20) || hw < 2 ? 1 : static_cast<int>(std::min(hw, 16u));
    const int band = 64;
    std::vector<std::string> chunks(static_cast<size_t>((pic.height + band - 1) / band));
    std::atomic<size_t> next{0};
    std::atomic<uint64_t> nonfinite{0};
    auto work = [&] {
        std::vector<uint8_t> scan(4 * static_cast<size_t>(pic.width));
        for (size_t c; (c = next++) < chunks.size();) {
            int y0 = static_cast<int>(c) * band, y1 = std::min(pic.height, y0 + band);
            std::string& buf = chunks[c];
            buf.reserve(static_cast<size_t>(y1 - y0) * (4 * static_cast<size_t>(pic.width) + 4));
            for (int row = y0; row < y1; ++row)
                nonfinite += encode_scanline(pic.px(0, row),
                                sparse ? &pic.sampled[static_cast<size_t>(row) * pic.width]
                                       : nullptr,
                                pic.width, scan.data(), buf);
        }
    };
    run_threads(nthreads, work);
    for (const auto& c : chunks)
        out.write(c.data(), static_cast<std::streamsize>(c.size()));
    out.flush();
    if (!out) throw Error(ErrorKind::System, "picture write error");
    return nonfinite.load();
}

void write_picture_file(const std::string& path, const Picture& pic) {
    OutputFile file(path);
    const std::string& tmp = file.temp_path();
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw system_error(tmp + ": cannot open");
        write_picture(out, pic);
        out.close();
        if (!out) throw Error(ErrorKind::System, tmp + ": write error");
    } catch (const Error& e) {
        if (e.kind() == ErrorKind::System) throw Error(ErrorKind::System, path + ": " + e.what());
        throw;
    }
    file.commit();
}

} // namespace rt
