// data_file.cpp: reading .dat files and interpolating in them as stock's data.c does.
#include "rtrace_core/cal/data_file.h"

#include "rtrace_core/error.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace rt::cal {

namespace {

// White-space separated words with '#' comments, counting lines for errors.
class Words {
  public:
    Words(const std::string& text, const std::string& name) : s_(text), name_(name) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(ErrorKind::User, name_ + ":" + std::to_string(line_) + ": " + what);
    }
    std::string next(const char* what) {
        for (;;) {
            while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])))
                if (s_[pos_++] == '\n') ++line_;
            if (pos_ < s_.size() && s_[pos_] == '#') {
                while (pos_ < s_.size() && s_[pos_] != '\n')
                    ++pos_;
                continue;
            }
            break;
        }
        if (pos_ >= s_.size()) fail(std::string("unexpected end of file (expected ") + what + ")");
        std::size_t start = pos_;
        while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_])) &&
               s_[pos_] != '#')
            ++pos_;
        return s_.substr(start, pos_ - start);
    }
    float real(const char* what) {
        std::string w = next(what);
        char* end = nullptr;
        double v = std::strtod(w.c_str(), &end);
        if (w.empty() || *end || !std::isfinite(v) || std::fabs(v) > 3.4e38)
            fail(std::string("bad ") + what + " \"" + w + "\"");
        return static_cast<float>(v);
    }
    long integer(const char* what) {
        std::string w = next(what);
        char* end = nullptr;
        long v = std::strtol(w.c_str(), &end, 10);
        if (w.empty() || *end) fail(std::string("bad ") + what + " \"" + w + "\"");
        return v;
    }

  private:
    const std::string& s_;
    const std::string& name_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

constexpr double kTiny = 1e-6; // stock's FTINY: coefficients this small contribute nothing

} // namespace

DataFile DataFile::parse(const std::string& text, const std::string& name) {
    DataFile d;
    d.name_ = name;
    Words w(text, name);
    long nd = w.integer("number of dimensions");
    if (nd < 1 || nd > kMaxDimensions)
        w.fail("bad number of dimensions " + std::to_string(nd) + " (1 to 6)");
    std::size_t total = 1;
    for (long i = 0; i < nd; ++i) {
        Dim dim;
        dim.org = w.real("dimension begin");
        float end = w.real("dimension end");
        long n = w.integer("point count");
        if (n < 2) w.fail("a dimension needs at least 2 points");
        if (n > 100000000 || total * static_cast<std::size_t>(n) > 100000000)
            w.fail("data array too large");
        dim.n = static_cast<int>(n);
        total *= static_cast<std::size_t>(n);
        dim.siz = end - dim.org;
        if (dim.siz == 0) { // the points are listed
            for (long j = 0; j < n; ++j)
                dim.p.push_back(w.real("point"));
            for (long j = 1; j + 1 < n; ++j)
                if ((dim.p[j - 1] < dim.p[j]) != (dim.p[j] < dim.p[j + 1]))
                    w.fail("points of dimension " + std::to_string(i + 1) + " are not monotonic");
            dim.org = dim.p[0];
            dim.siz = dim.p[n - 1] - dim.p[0];
            if (dim.siz == 0)
                w.fail("points of dimension " + std::to_string(i + 1) + " are all equal");
        }
        d.dim_.push_back(std::move(dim));
    }
    d.data_.reserve(total);
    for (std::size_t i = 0; i < total; ++i)
        d.data_.push_back(w.real("data value"));
    // Anything after the values is ignored, as stock ignores it.
    return d;
}

DataFile DataFile::load(const SearchPath& path, const std::string& name) {
    std::string p = path.find(name);
    if (p.empty()) throw Error(ErrorKind::System, "cannot find data file \"" + name + "\"");
    return parse(read_text_file(p), p);
}

DataFile DataFile::grid(const std::string& name, const std::vector<Axis>& axes,
                        std::vector<float> values) {
    DataFile f;
    f.name_ = name;
    std::size_t total = 1;
    for (const Axis& a : axes) {
        if (a.n < 2) throw Error(ErrorKind::Internal, name + ": a data axis needs two points");
        Dim d;
        d.org = static_cast<float>(a.org);
        d.siz = static_cast<float>(a.siz);
        d.n = a.n;
        f.dim_.push_back(d);
        total *= static_cast<std::size_t>(a.n);
    }
    if (axes.empty() || axes.size() > kMaxDimensions || values.size() != total)
        throw Error(ErrorKind::Internal, name + ": data grid of the wrong size");
    f.data_ = std::move(values);
    return f;
}

double DataFile::value(const double* pt) const {
    return interp(0, 0, pt, 1.0);
}

double DataFile::interp(int d, std::size_t offset, const double* pt, double coef) const {
    if (-kTiny <= coef && coef <= kTiny) return 0;
    const Dim& dim = dim_[d];
    std::size_t stride = 1;
    for (std::size_t j = d + 1; j < dim_.size(); ++j)
        stride *= static_cast<std::size_t>(dim_[j].n);
    // The coordinate in units of divisions, and the division it falls in (clamped to the ends).
    double x;
    int i;
    if (dim.p.empty()) {
        x = (pt[0] - dim.org) / dim.siz * static_cast<double>(dim.n - 1);
        i = !(x >= 0) ? 0 : x > dim.n - 2 ? dim.n - 2 : static_cast<int>(x);
    } else {
        int lower = dim.siz > 0 ? 0 : dim.n, upper = dim.siz > 0 ? dim.n : 0;
        do {
            i = (lower + upper) >> 1;
            if (pt[0] >= dim.p[i])
                lower = i;
            else
                upper = i;
        } while (i != (lower + upper) >> 1);
        if (i > dim.n - 2) i = dim.n - 2;
        x = i + (pt[0] - dim.p[i]) / (dim.p[i + 1] - dim.p[i]);
    }
    if (!std::isfinite(x)) return 0;
    double c0, c1;
    if (x > i + 2) { // far past the high end: taper
        c0 = 1. / (i - 1 - x);
        c1 = -2. * c0;
    } else if (x < i - 1) { // far past the low end
        c1 = 1. / (x - i);
        c0 = -2. * c1;
    } else {
        c0 = i + 1 - x;
        c1 = x - i;
    }
    c0 *= coef;
    c1 *= coef;
    std::size_t at = offset + static_cast<std::size_t>(i) * stride;
    if (d + 1 < dimensions())
        return interp(d + 1, at, pt + 1, c0) + interp(d + 1, at + stride, pt + 1, c1);
    return c0 * data_[at] + c1 * data_[at + 1];
}

} // namespace rt::cal
