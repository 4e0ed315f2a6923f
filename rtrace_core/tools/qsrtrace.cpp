// qsrtrace.cpp: an rtrace-compatible ray evaluator on the core: rays ("ox oy oz dx dy dz") on
// stdin, their values on stdout, in input order whatever the thread count, with rtrace's options
// and defaults for what the core supports (-h, -ov, -f[afd][afd], -ld, -n and the rendering
// options).
#include "rtrace_core/mat_func.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/threads.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/error.h"
#include "rtrace_core/options.h"
#include "rtrace_core/render.h"
#include "rtrace_core/rng.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/scene_lexer.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <poll.h>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

const char* const kTool = "qsrtrace";
const char* const kStdin = "<stdin>";

struct Options {
    rt::RenderOptions render;
    bool header = true; // -h
    char in_fmt = 'a';  // -f: a ascii, f float, d double
    char out_fmt = 'a';
    bool limit_dist = false; // -ld: a direction's length limits the ray
    bool warnings = true;    // -w
    int threads = 0;         // -n, 0 = all cores
    std::vector<std::string> scenes;
    std::string command_line;
};

// rtrace's defaults where they differ from rpict's (radiance-notes section 2).
rt::RenderOptions rtrace_defaults() {
    rt::RenderOptions r;
    r.ds = 0.2;
    r.dt = 0.03;
    r.dc = 0.75;
    r.dr = 2;
    r.aa = 0.1;
    r.ar = 256;
    r.ad = 1024;
    r.as = 512;
    r.lr = -10;
    r.uncorrelated = true;
    return r;
}

[[noreturn]] void usage_error(const std::string& what) {
    throw rt::user_error(what);
}

const char* format_name(char f) {
    return f == 'a' ? "ascii" : f == 'f' ? "float" : "double";
}

std::string defaults_text(const Options& o) {
    char b[512];
    std::snprintf(b, sizeof b,
                  "-n %-9d\t\t\t# number of threads (0 = all cores; output never depends on it)\n"
                  "-ld%c\t\t\t\t# limit distance %s\n"
                  "-h%c\t\t\t\t# %s header\n"
                  "-f%c%c\t\t\t\t# format input/output = %s/%s\n"
                  "-ov\t\t\t\t# output value\n",
                  o.threads, o.limit_dist ? '+' : '-', o.limit_dist ? "on" : "off",
                  o.header ? '+' : '-', o.header ? "output" : "no", o.in_fmt, o.out_fmt,
                  format_name(o.in_fmt), format_name(o.out_fmt));
    std::string s = b;
    // The rendering options, as rpict's -defaults prints them, less the view and picture lines.
    std::istringstream all(rt::defaults_text(o.render, rt::PictureOptions{}));
    for (std::string line; std::getline(all, line);) {
        static const char* const keep[] = {"-w", "-i", "-u", "-bv", "-d", "-s", "-a", "-m", "-l"};
        for (const char* k : keep)
            if (line.rfind(k, 0) == 0) {
                s += line + "\n";
                break;
            }
    }
    return s;
}


bool format_letter(char c) {
    return c == 'a' || c == 'f' || c == 'd';
}

Options parse(const std::vector<std::string>& args, bool& done) {
    Options o;
    o.render = rtrace_defaults();
    done = false;
    o.command_line = kTool;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a.empty() || a[0] != '-') {
            o.scenes.push_back(a);
            continue;
        }
        if (a == "-")
            usage_error("rays come on stdin; give the scene as .rad files, not -");
        const size_t first = i;
        int n = rt::parse_render_option(o.render, args, i);
        if (n < 0) {
            auto need = [&](int k) -> const std::string& {
                if (i + k >= args.size())
                    usage_error("missing value for option " + a);
                return args[i + k];
            };
            n = 0;
            if (a == "-defaults" || a == "-help") {
                std::fputs(defaults_text(o).c_str(), stdout);
                done = true;
                return o;
            } else if (a == "-version") {
                std::printf("%s %s (qsr ray evaluator; RADIANCE 6.1 rtrace compatible)\n", kTool,
                            QSR_VERSION);
                done = true;
                return o;
            } else if (a == "-features") {
                std::fputs(
                    "VirtualSources SecondarySources SourceSubsampling SourceVisibility "
                    "AdaptiveShadowTesting\n"
                    "SpecularSampling BackFaceVisibility Aliases IrradianceCalc RussianRoulette\n"
                    "AmbientModifierSelection AmbientAveraging AmbientValueSharing\n"
                    "Outputs=v Formats=a,f,d Multithreaded ReadsRadFiles\n",
                    stdout);
                done = true;
                return o;
            } else if (rt::parse_bool_option(a, "-h", o.header) ||
                       rt::parse_bool_option(a, "-ld", o.limit_dist) ||
                       rt::parse_bool_option(a, "-w", o.warnings)) {
            } else if (a.rfind("-o", 0) == 0) {
                // rtrace's output specification: letters after -o, one value each per ray.
                const std::string spec = a.substr(2);
                if (spec.empty())
                    usage_error("empty output specification -o");
                for (char c : spec)
                    if (c != 'v')
                        usage_error("output '" + std::string(1, c) +
                                    "' (in " + a + ") is not supported yet; only -ov (value)");
                if (spec != "v")
                    usage_error("output specification " + a +
                                " is not supported yet; only -ov");
            } else if (a.rfind("-f", 0) == 0 && a.size() >= 3 && a.size() <= 4) {
                const char i_f = a[2], o_f = a.size() == 4 ? a[3] : a[2];
                if (o_f == 'c' && format_letter(i_f))
                    usage_error("output format 'c' (RGBE, " + a +
                                ") is not supported yet");
                if (!format_letter(i_f) || !format_letter(o_f))
                    usage_error("bad format " + a + " (-f[afd][afd])");
                o.in_fmt = i_f;
                o.out_fmt = o_f;
            } else if (a == "-n") {
                auto v = rt::parse_int(need(1), 1, 1024);
                if (!v) usage_error("bad thread count \"" + need(1) + "\"");
                o.threads = static_cast<int>(*v);
                n = 1;
            } else if (a == "-x" || a == "-y") {
                usage_error("option " + a +
                            " (output resolution) is not supported yet");
            } else if (a.rfind("-I", 0) == 0) {
                usage_error("option " + a +
                            " (irradiance at points) is not supported yet");
            } else if (a == "-e" || a == "-f" || a == "-P" || a == "-PP" || a == "-te" ||
                       a == "-ti" || a == "-tE" || a == "-tI") {
                usage_error("option " + a + " is not supported yet");
            } else if (a == "-ap" || a == "-am" || a == "-ac" || a == "-aC") {
                usage_error("option " + a +
                            " (photon mapping) is not supported yet");
            } else if (a == "-cs" || a == "-cw") {
                usage_error("option " + a +
                            " (spectral rendering) is not supported yet");
            } else {
                usage_error("command line error at '" + a + "'");
            }
        }
        for (size_t k = first; k <= first + static_cast<size_t>(n); ++k)
            o.command_line += " " + args[k];
        i += static_cast<size_t>(n);
    }
    return o;
}

// Buffered reading of stdin that knows when no more input is waiting, so that values are written
// and flushed as soon as the rays so far are traced (a program that sends one ray and waits for
// its value works, as with rtrace), while a stream is still traced in large batches.
class Input {
  public:
    explicit Input(int fd) : fd_(fd) {}
    // Next byte, or -1 at the end of the input.
    int get() {
        if (pos_ == len_ && !fill()) return -1;
        return static_cast<unsigned char>(buf_[pos_++]);
    }
    int peek() {
        if (pos_ == len_ && !fill()) return -1;
        return static_cast<unsigned char>(buf_[pos_]);
    }
    bool buffered() const { return pos_ < len_; }
    // True when the next read would wait for the writer.
    bool would_block() const {
        if (pos_ < len_ || eof_) return false;
        struct pollfd p {
            fd_, POLLIN, 0
        };
        return ::poll(&p, 1, 0) == 0;
    }
    // Reads exactly n bytes; returns the number read (less only at the end of the input).
    size_t read(char* dst, size_t n) {
        size_t got = 0;
        while (got < n) {
            if (pos_ == len_ && !fill()) break;
            size_t k = std::min(n - got, len_ - pos_);
            std::memcpy(dst + got, buf_ + pos_, k);
            pos_ += k;
            got += k;
        }
        return got;
    }

  private:
    int fd_;
    char buf_[1 << 16];
    size_t pos_ = 0, len_ = 0;
    bool eof_ = false;
    bool fill() {
        if (eof_) return false;
        for (;;) {
            ssize_t k = ::read(fd_, buf_, sizeof buf_);
            if (k < 0 && errno == EINTR) continue;
            if (k < 0) throw rt::system_error("cannot read rays from stdin");
            if (k == 0) {
                eof_ = true;
                return false;
            }
            pos_ = 0;
            len_ = static_cast<size_t>(k);
            return true;
        }
    }
};

struct RayIn {
    rt::Vec3 org, dir;
};

// Reads rays in rtrace's input formats; errors name stdin's line (ASCII) or ray number (binary).
class RayReader {
  public:
    RayReader(Input& in, char fmt) : in_(in), fmt_(fmt) { skip_header(); }
    // Next ray into r; false at the end of the input.
    bool next(RayIn& r) {
        double v[6];
        if (fmt_ == 'a') {
            for (int k = 0; k < 6; ++k) {
                std::string w;
                const int line = word(w);
                if (w.empty()) {
                    if (k == 0) return false;
                    usage_error(std::string(kStdin) + ":" + std::to_string(line_) +
                                ": incomplete ray (" + std::to_string(k) +
                                " of 6 numbers: ox oy oz dx dy dz)");
                }
                char* end = nullptr;
                v[k] = std::strtod(w.c_str(), &end);
                if (*end || !std::isfinite(v[k]))
                    usage_error(std::string(kStdin) + ":" + std::to_string(line) +
                                ": bad number \"" + w + "\" in ray input (want ox oy oz dx dy dz)");
            }
        } else {
            const size_t size = fmt_ == 'f' ? sizeof(float) : sizeof(double);
            char b[6 * sizeof(double)];
            const size_t got = in_.read(b, 6 * size);
            if (got == 0) return false;
            if (got < 6 * size)
                usage_error(std::string(kStdin) + ": incomplete ray " + std::to_string(rays_ + 1) +
                            " at the end (" + std::to_string(got) + " of " +
                            std::to_string(6 * size) + " bytes)");
            for (int k = 0; k < 6; ++k) {
                if (fmt_ == 'f') {
                    float f;
                    std::memcpy(&f, b + k * size, size);
                    v[k] = f;
                } else {
                    std::memcpy(&v[k], b + k * size, size);
                }
                if (!std::isfinite(v[k]))
                    usage_error(std::string(kStdin) + ": ray " + std::to_string(rays_ + 1) +
                                ": not a finite number");
            }
        }
        ++rays_;
        r.org = {v[0], v[1], v[2]};
        r.dir = {v[3], v[4], v[5]};
        return true;
    }
    // True when no more input is waiting (whitespace already here is passed over first).
    bool would_block() {
        if (fmt_ == 'a')
            while (in_.buffered() && std::isspace(in_.peek()))
                if (in_.get() == '\n') ++line_;
        return in_.would_block();
    }

  private:
    Input& in_;
    char fmt_;
    int line_ = 1;
    uint64_t rays_ = 0;

    // The next whitespace-separated word; returns its line.
    int word(std::string& w) {
        int c;
        while ((c = in_.peek()) >= 0 && std::isspace(c)) {
            if (c == '\n') ++line_;
            in_.get();
        }
        const int line = line_;
        while ((c = in_.peek()) >= 0 && !std::isspace(c))
            w += static_cast<char>(in_.get());
        return line;
    }
    // A Radiance header in front of the rays (a tool that writes one) is passed over.
    void skip_header() {
        if (in_.peek() != '#') return;
        std::string magic;
        for (int c; magic.size() < 10 && (c = in_.peek()) >= 0 && c != '\n';)
            magic += static_cast<char>(in_.get());
        if (magic != "#?RADIANCE")
            usage_error(std::string(kStdin) + ":1: bad number \"" + magic +
                        "\" in ray input (want ox oy oz dx dy dz)");
        // Lines up to the first empty one.
        std::string line;
        for (int c; (c = in_.get()) >= 0;) {
            if (c != '\n') {
                line += static_cast<char>(c);
                continue;
            }
            ++line_;
            if (line.empty() && line_ > 2) return;
            if (line.rfind("FORMAT=", 0) == 0) {
                std::string f = line.substr(7);
                f.erase(0, f.find_first_not_of(" \t"));
                if (f != format_name(fmt_))
                    usage_error(std::string(kStdin) + ":" + std::to_string(line_ - 1) +
                                ": input is FORMAT=" + f + ", but -f says " + format_name(fmt_));
            }
            line.clear();
        }
    }
};

// Writes values in rtrace's output formats. ASCII has nine significant digits, so a value goes
// through the text as the exact float qsrpict would have stored (rtrace's %e keeps seven).
class ValueWriter {
  public:
    explicit ValueWriter(char fmt) : fmt_(fmt) {}
    void put(const rt::Color& c) {
        if (fmt_ == 'a') {
            char b[96];
            const int n = std::snprintf(b, sizeof b, "%.8e\t%.8e\t%.8e\t\n",
                                        static_cast<double>(static_cast<float>(c.r)),
                                        static_cast<double>(static_cast<float>(c.g)),
                                        static_cast<double>(static_cast<float>(c.b)));
            buf_.append(b, static_cast<size_t>(n));
        } else if (fmt_ == 'f') {
            const float f[3] = {static_cast<float>(c.r), static_cast<float>(c.g),
                                static_cast<float>(c.b)};
            buf_.append(reinterpret_cast<const char*>(f), sizeof f);
        } else {
            const double d[3] = {c.r, c.g, c.b};
            buf_.append(reinterpret_cast<const char*>(d), sizeof d);
        }
        if (buf_.size() >= (1u << 16)) flush();
    }
    void write_text(const std::string& s) { buf_ += s; }
    void flush() {
        size_t off = 0;
        while (off < buf_.size()) {
            ssize_t k = ::write(1, buf_.data() + off, buf_.size() - off);
            if (k < 0 && errno == EINTR) continue;
            if (k < 0) throw rt::system_error("write error");
            off += static_cast<size_t>(k);
        }
        buf_.clear();
    }

  private:
    char fmt_;
    std::string buf_;
};

// A ray's random stream. With -u+ (rtrace's default) it comes from the ray's place in the input:
// every ray has its own, and a run gives the same values whatever -n is. With -u- it comes from
// the ray itself, so the same ray gives the same value wherever it comes.
uint64_t ray_seed(const RayIn& r, uint64_t index, bool uncorrelated) {
    if (uncorrelated)
        return rt::pixel_seed(static_cast<int>(index & 0xffffffffu), static_cast<int>(index >> 32),
                              1);
    uint64_t h = 0;
    const double v[6] = {r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z};
    for (double d : v) {
        uint64_t bits;
        std::memcpy(&bits, &d, sizeof bits);
        h = rt::pixel_seed(static_cast<int>(bits & 0xffffffffu), static_cast<int>(bits >> 32), h);
    }
    return h;
}

// The value of one ray, as rtrace -ov gives it: a zero direction gives zero.
rt::Color trace_ray(const rt::Renderer& ren, const RayIn& in, uint64_t seed, bool limit_dist) {
    rt::Vec3 dir = in.dir;
    const double len = rt::length(dir);
    if (!(len > 0)) return rt::Color();
    // A direction that is unit to rounding is traced as given, so a ray written by qsrpict -Er is
    // traced bit for bit as qsrpict traces it.
    if (std::fabs(len - 1.0) > 1e-15) dir *= 1.0 / len;
    rt::Rng rng(seed);
    rt::Ray r = ren.primary(in.org, dir, limit_dist ? len : 0.0, &rng);
    ren.stats().primary_rays.add();
    ren.trace(r);
    rt::Color c = r.col;
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= 0) || !std::isfinite(c[i])) c[i] = 0; // as qsrpict: never a NaN or a negative
    return c;
}

// Rays per batch: enough work per thread to hide the hand-out, small enough to keep output flowing.
constexpr size_t kBatch = 4096;

int run(int argc, char** argv) {
    bool done = false;
    Options o = parse(rt::expand_option_args(argc, argv), done);
    if (done) return 0;
    if (o.scenes.empty())
        usage_error("no scene file given (qsrtrace reads .rad scene files; rays come on stdin)");
    for (auto& f : o.scenes) {
        std::ifstream in(f, std::ios::binary);
        if (!in)
            throw rt::system_error("cannot open scene file \"" + f + "\"");
    }
    rt::SceneReadOptions so;
    so.tools_dir = rt::executable_dir();
    rt::Scene scene = rt::read_scene(o.scenes, so);
    if (o.warnings)
        for (auto& w : scene.warnings)
            std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
    rt::Renderer ren(scene, o.render);
    if (o.warnings)
        for (auto& w : ren.ambient().warnings())
            std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
    const int threads = o.threads > 0
                            ? o.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    ValueWriter out(o.out_fmt);
    if (o.header) {
        std::string h = "#?RADIANCE\n" + o.command_line + "\n";
        h += std::string("SOFTWARE= qsr ") + QSR_VERSION +
             " qsrtrace (RADIANCE 6.1 rtrace compatible)\n";
        h += "NCOMP=3\n";
        if (o.out_fmt != 'a') {
            const uint16_t one = 1;
            uint8_t first;
            std::memcpy(&first, &one, 1);
            h += first ? "BigEndian=0\n" : "BigEndian=1\n";
        }
        h += std::string("FORMAT=") + format_name(o.out_fmt) + "\n\n";
        out.write_text(h);
        out.flush();
    }

    Input input(0);
    RayReader reader(input, o.in_fmt);
    std::vector<RayIn> batch;
    std::vector<rt::Color> values;
    batch.reserve(kBatch);
    uint64_t index = 0;
    bool more = true;
    while (more) {
        // Read until the batch is full, the input ends, or the writer makes us wait; a zero
        // direction ends the batch too (rtrace flushes its output there).
        batch.clear();
        bool flush_after = false;
        while (batch.size() < kBatch) {
            if (!batch.empty() && reader.would_block()) {
                flush_after = true;
                break;
            }
            RayIn r;
            if (!reader.next(r)) {
                more = false;
                break;
            }
            batch.push_back(r);
            if (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0) {
                flush_after = true;
                break;
            }
        }
        if (batch.empty()) break;
        values.assign(batch.size(), rt::Color());
        const uint64_t base = index;
        std::atomic<size_t> next{0};
        std::exception_ptr failure;
        std::atomic<bool> failed{false};
        auto work = [&] {
            try {
                for (size_t k; !failed.load() && (k = next.fetch_add(16)) < batch.size();)
                    for (size_t j = k; j < std::min(k + 16, batch.size()); ++j)
                        values[j] = trace_ray(ren, batch[j],
                                              ray_seed(batch[j], base + j, o.render.uncorrelated),
                                              o.limit_dist);
            } catch (...) {
                if (!failed.exchange(true)) failure = std::current_exception();
            }
        };
        const int nt = static_cast<int>(
            std::min<size_t>(static_cast<size_t>(threads), (batch.size() + 15) / 16));
        rt::run_threads(nt, work);
        if (failure) std::rethrow_exception(failure);
        for (const rt::Color& c : values)
            out.put(c);
        index += batch.size();
        if (flush_after || !more) out.flush();
    }
    out.flush();
    ren.ambient().finish(); // -af: the last records
    if (o.warnings)
        for (const std::string& w : {rt::pattern_warning(scene), rt::function_material_warning(scene)})
            if (!w.empty()) std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
