// ambient_file.cpp: reading, checking and appending -af ambient files, with whole-file fcntl locks
// so that several processes can share one file (as stock Radiance's ambsync() does).
#include "rtrace_core/ambient_file.h"

#include "rtrace_core/error.h"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rt {
namespace {

const unsigned char kMagic[4] = {'Q', 'S', 'A',
                                 static_cast<unsigned char>(AmbientFile::kRecordSize)};
constexpr size_t kMaxHeader = 1 << 16;

void put_float(unsigned char*& o, float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    *o++ = static_cast<unsigned char>(u >> 24);
    *o++ = static_cast<unsigned char>(u >> 16);
    *o++ = static_cast<unsigned char>(u >> 8);
    *o++ = static_cast<unsigned char>(u);
}

float get_float(const unsigned char*& i) {
    uint32_t u =
        (uint32_t(i[0]) << 24) | (uint32_t(i[1]) << 16) | (uint32_t(i[2]) << 8) | uint32_t(i[3]);
    i += 4;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

void write_all(int fd, const void* buf, size_t n, long long off, const std::string& path) {
    const char* p = static_cast<const char*>(buf);
    while (n > 0) {
        ssize_t w = ::pwrite(fd, p, n, off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) throw system_error("cannot write ambient file \"" + path + "\"");
        p += w;
        n -= static_cast<size_t>(w);
        off += w;
    }
}

size_t read_all(int fd, void* buf, size_t n, long long off, const std::string& path) {
    char* p = static_cast<char*>(buf);
    size_t got = 0;
    while (got < n) {
        ssize_t r = ::pread(fd, p + got, n - got, off + static_cast<long long>(got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) throw system_error("cannot read ambient file \"" + path + "\"");
        if (r == 0) break;
        got += static_cast<size_t>(r);
    }
    return got;
}

std::string now(const char* fmt, bool gmt) {
    std::time_t t = std::time(nullptr);
    std::tm tmv;
    if (gmt)
        gmtime_r(&t, &tmv);
    else
        localtime_r(&t, &tmv);
    char b[64];
    std::strftime(b, sizeof(b), fmt, &tmv);
    return b;
}

std::string value_of(const std::vector<std::string>& lines, const std::string& var, bool& found) {
    found = false;
    std::string v;
    for (auto& l : lines)
        if (l.compare(0, var.size(), var) == 0) {
            v = l.substr(var.size());
            size_t b = v.find_first_not_of(" \t");
            v = b == std::string::npos ? "" : v.substr(b);
            found = true;
        }
    return v;
}

// The options that differ between two option strings ("-ab 1 -ad 512 ... -bv+"), as "-ab 2 (file:
// -ab 1)" or "-aH- (file: -aH+)".
std::string option_differences(const std::string& file, const std::string& mine) {
    auto split = [](const std::string& s) {
        std::vector<std::pair<std::string, std::string>> v;
        size_t i = 0;
        while (i < s.size()) {
            size_t e = s.find(' ', i);
            std::string w = s.substr(i, e == std::string::npos ? std::string::npos : e - i);
            i = e == std::string::npos ? s.size() : e + 1;
            if (w.empty()) continue;
            const bool name =
                w[0] == '-' && w.size() > 1 && !(w[1] >= '0' && w[1] <= '9') && w[1] != '.';
            const char last = w.back();
            if (name && w.size() > 2 && (last == '+' || last == '-')) // a switch: "-bv+"
                v.push_back({w.substr(0, w.size() - 1), std::string(1, last)});
            else if (name || v.empty())
                v.push_back({w, ""});
            else
                v.back().second += (v.back().second.empty() ? "" : " ") + w;
        }
        return v;
    };
    auto a = split(file), b = split(mine);
    std::string out;
    auto find = [](const std::vector<std::pair<std::string, std::string>>& v,
                   const std::string& k) -> const std::string* {
        for (auto& p : v)
            if (p.first == k) return &p.second;
        return nullptr;
    };
    auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
    auto show = [](const std::string& k, const std::string& v) {
        return v == "+" || v == "-" ? k + v : k + " " + v;
    };
    for (auto& p : b) {
        const std::string* f = find(a, p.first);
        if (!f)
            add(show(p.first, p.second) + " (file: none)");
        else if (*f != p.second)
            add(show(p.first, p.second) + " (file: " + show(p.first, *f) + ")");
    }
    for (auto& p : a)
        if (!find(b, p.first)) add("no " + p.first + " (file: " + show(p.first, p.second) + ")");
    return out.empty() ? file : out;
}

} // namespace

void AmbientFile::encode(const AmbientRecord& r, unsigned char* o) {
    *o++ = r.level;
    put_float(o, r.weight);
    for (float f : r.pos)
        put_float(o, f);
    for (float f : r.normal)
        put_float(o, f);
    put_float(o, r.radius);
    put_float(o, r.radius1);
    for (float f : r.udir)
        put_float(o, f);
    for (float f : r.gpos)
        put_float(o, f);
    for (float f : r.gdir)
        put_float(o, f);
    for (float f : r.value)
        put_float(o, f);
}

bool AmbientFile::decode(const unsigned char* i, AmbientRecord& r) {
    r = AmbientRecord();
    r.level = *i++;
    r.weight = get_float(i);
    for (float& f : r.pos)
        f = get_float(i);
    for (float& f : r.normal)
        f = get_float(i);
    r.radius = get_float(i);
    r.radius1 = get_float(i);
    for (float& f : r.udir)
        f = get_float(i);
    for (float& f : r.gpos)
        f = get_float(i);
    for (float& f : r.gdir)
        f = get_float(i);
    for (float& f : r.value)
        f = get_float(i);
    return r.valid();
}

AmbientFile::AmbientFile(const std::string& path, const std::string& command,
                         const std::string& options, const std::string& cube)
    : path_(path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT, 0666);
    if (fd_ < 0 && (errno == EACCES || errno == EROFS)) {
        fd_ = ::open(path.c_str(), O_RDONLY);
        read_only_ = fd_ >= 0;
    }
    if (fd_ < 0) throw system_error("cannot open ambient file \"" + path + "\"");
    try {
        lock(!read_only_);
        struct stat st;
        if (::fstat(fd_, &st) < 0) throw system_error("cannot stat ambient file \"" + path + "\"");
        if (st.st_size == 0) {
            if (read_only_)
                throw user_error("ambient file \"" + path + "\" is empty and cannot be written");
            std::string h = "#?RADIANCE\n" + command +
                            "\nSOFTWARE= qsr " QSR_VERSION " (RADIANCE 6.1 compatible)\n" +
                            now("CAPDATE= %Y:%m:%d %H:%M:%S\n", false) +
                            now("GMT= %Y:%m:%d %H:%M:%S\n", true) + "QSR_AMBIENT= " + options +
                            "\nQSR_SCENE_CUBE= " + cube + "\nFORMAT=Radiance_ambval\n\n";
            h.append(reinterpret_cast<const char*>(kMagic), 4);
            write_all(fd_, h.data(), h.size(), 0, path);
            pos_ = static_cast<long long>(h.size());
        } else {
            // The header: text lines up to the first empty line.
            std::string head(std::min<size_t>(kMaxHeader, static_cast<size_t>(st.st_size)), '\0');
            head.resize(read_all(fd_, &head[0], head.size(), 0, path));
            size_t end = head.find("\n\n");
            const std::string what = "ambient file \"" + path + "\"";
            if (head.compare(0, 11, "#?RADIANCE\n") != 0 || end == std::string::npos)
                throw user_error(what + " is not a Radiance ambient file");
            std::vector<std::string> lines;
            for (size_t b = 11; b <= end;) {
                size_t e = head.find('\n', b);
                lines.push_back(head.substr(b, e - b));
                b = e + 1;
            }
            bool has_fmt, has_opt, has_cube;
            std::string fmt = value_of(lines, "FORMAT=", has_fmt);
            if (!has_fmt || fmt != "Radiance_ambval")
                throw user_error(what + " is not a Radiance ambient file (FORMAT=" + fmt + ")");
            std::string opt = value_of(lines, "QSR_AMBIENT=", has_opt);
            std::string cb = value_of(lines, "QSR_SCENE_CUBE=", has_cube);
            pos_ = static_cast<long long>(end + 2);
            unsigned char magic[4] = {0, 0, 0, 0};
            read_all(fd_, magic, 4, pos_, path);
            if (has_opt && std::memcmp(magic, kMagic, 3) == 0 && magic[3] != kMagic[3])
                throw user_error(what + " holds " + std::to_string(magic[3]) +
                                 "-byte records of another qsrpict version (this one writes " +
                                 std::to_string(kRecordSize) + "); give another file");
            if (!has_opt || std::memcmp(magic, kMagic, 4) != 0)
                throw user_error(what + " was written by another program (" +
                                 (lines.empty() ? std::string("?") : lines[0].substr(0, 60)) +
                                 "); qsrpict reads only the ambient files qsrpict writes");
            if (opt != options)
                throw user_error(what + " was written with other ambient options: this run has " +
                                 option_differences(opt, options) +
                                 "; give the same options or another file");
            if (cb != cube)
                throw user_error(what + " was written for another scene (scene cube " + cb +
                                 "; this scene " + cube + ")");
            pos_ += 4;
            loaded_ = read_new(!read_only_);
        }
        unlock();
    } catch (...) {
        ::close(fd_);
        fd_ = -1;
        throw;
    }
}

AmbientFile::~AmbientFile() {
    if (fd_ >= 0) ::close(fd_);
}

void AmbientFile::lock(bool exclusive) {
    struct flock fl;
    std::memset(&fl, 0, sizeof(fl));
    fl.l_type = exclusive ? F_WRLCK : F_RDLCK;
    fl.l_whence = SEEK_SET;
    while (::fcntl(fd_, F_SETLKW, &fl) < 0)
        if (errno != EINTR) throw system_error("cannot lock ambient file \"" + path_ + "\"");
}

void AmbientFile::unlock() {
    struct flock fl;
    std::memset(&fl, 0, sizeof(fl));
    fl.l_type = F_UNLCK;
    fl.l_whence = SEEK_SET;
    ::fcntl(fd_, F_SETLK, &fl);
}

// Reads the whole records between pos_ and the end of the file. A cut-off record at the end is
// what a writer killed mid-write leaves: with the exclusive lock held it is removed, as stock does.
std::vector<AmbientRecord> AmbientFile::read_new(bool may_truncate) {
    std::vector<AmbientRecord> out;
    struct stat st;
    if (::fstat(fd_, &st) < 0) throw system_error("cannot stat ambient file \"" + path_ + "\"");
    long long avail = static_cast<long long>(st.st_size) - pos_;
    if (avail <= 0) return out;
    size_t n = static_cast<size_t>(avail) / kRecordSize;
    std::vector<unsigned char> buf(n * kRecordSize);
    size_t got = read_all(fd_, buf.data(), buf.size(), pos_, path_);
    n = got / kRecordSize;
    out.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        AmbientRecord r;
        if (decode(&buf[i * kRecordSize], r))
            out.push_back(r);
        else
            ++bad_;
    }
    pos_ += static_cast<long long>(n * kRecordSize);
    if (pos_ < static_cast<long long>(st.st_size) && may_truncate) {
        ++bad_;
        if (::ftruncate(fd_, pos_) < 0)
            throw system_error("cannot truncate ambient file \"" + path_ + "\"");
    }
    return out;
}

std::vector<AmbientRecord> AmbientFile::sync(const std::vector<AmbientRecord>& mine) {
    if (fd_ < 0) return {};
    const bool write = !mine.empty() && !read_only_;
    lock(write);
    try {
        std::vector<AmbientRecord> others = read_new(write);
        if (write) {
            std::vector<unsigned char> buf(mine.size() * kRecordSize);
            for (size_t i = 0; i < mine.size(); ++i)
                encode(mine[i], &buf[i * kRecordSize]);
            write_all(fd_, buf.data(), buf.size(), pos_, path_);
            pos_ += static_cast<long long>(buf.size());
        }
        unlock();
        return others;
    } catch (...) {
        unlock();
        throw;
    }
}

} // namespace rt
