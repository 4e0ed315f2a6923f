// binary_io.cpp: Radiance's portable binary input and the stored object list (the facts of
// portio.c and sceneio.c: big-endian integers, reals as a 31-bit mantissa and an exponent).
#include "rtrace_core/binary_io.h"

#include "rtrace_core/error.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rt {

void BinReader::fail(const std::string& what) const {
    throw user_error(name_ + ": " + what);
}

std::vector<std::string> BinReader::header(bool& ok) {
    std::vector<std::string> lines;
    ok = data_.compare(0, 10, "#?RADIANCE") == 0;
    if (!ok) return lines;
    size_t p = 0;
    for (;;) {
        size_t nl = data_.find('\n', p);
        if (nl == std::string::npos) fail(truncated_ + " (no end of header)");
        std::string line = data_.substr(p, nl - p);
        p = nl + 1;
        if (line.empty()) break;
        lines.push_back(line);
    }
    pos_ = p;
    return lines;
}

int BinReader::byte() {
    if (pos_ >= data_.size()) fail(truncated_);
    return static_cast<unsigned char>(data_[pos_++]);
}

double BinReader::real() {
    int64_t m = integer(4);
    int e = static_cast<int>(integer(1));
    if (m == 0) return 0.0;
    double d = (static_cast<double>(m) + 0.5 - (m < 0)) * (1.0 / 0x7fffffff);
    return std::ldexp(d, e);
}

std::string BinReader::str() {
    size_t z = data_.find('\0', pos_);
    if (z == std::string::npos) fail(truncated_);
    std::string s = data_.substr(pos_, z - pos_);
    pos_ = z + 1;
    return s;
}

std::string read_binary_file(const std::string& path, const std::string& what) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw system_error("cannot open " + what + " \"" + path + "\"");
    std::ostringstream ss;
    ss << f.rdbuf();
    if (f.bad()) throw system_error("cannot read " + what + " \"" + path + "\"");
    return ss.str();
}

std::string header_format(const std::vector<std::string>& header) {
    for (auto& l : header)
        if (l.compare(0, 7, "FORMAT=") == 0) return l.substr(7);
    return "";
}

std::string real_text(double v) {
    char buf[40];
    for (int prec = 6; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::vector<RawRecord> read_binary_objects(BinReader& in, int objsize) {
    std::vector<std::string> types;
    for (std::string t = in.str(); !t.empty(); t = in.str()) {
        if (types.size() >= 256) in.fail("damaged object type table");
        types.push_back(t);
    }
    std::vector<RawRecord> objs;
    for (;;) {
        int64_t t = in.integer(1);
        if (t == -1) break; // terminator
        if (t < 0 || static_cast<size_t>(t) >= types.size())
            in.fail("object " + std::to_string(objs.size() + 1) + ": reference to unknown type");
        RawRecord r;
        r.type = types[static_cast<size_t>(t)];
        int64_t mod = in.integer(objsize);
        if (mod == -1)
            r.modifier = "void";
        else if (mod < 0 || static_cast<size_t>(mod) >= objs.size())
            in.fail("object " + std::to_string(objs.size() + 1) + ": modifier index " +
                    std::to_string(mod) + " out of range");
        else
            r.modifier = objs[static_cast<size_t>(mod)].id;
        r.id = in.str();
        int64_t ns = in.integer(2);
        if (ns < 0) in.fail("object " + std::to_string(objs.size() + 1) + ": bad argument count");
        for (int64_t i = 0; i < ns; ++i)
            r.sargs.push_back(in.str());
        int64_t nr = in.integer(2);
        if (nr < 0) in.fail("object " + std::to_string(objs.size() + 1) + ": bad argument count");
        for (int64_t i = 0; i < nr; ++i) {
            double v = in.real();
            r.rargs.push_back(v);
            r.rarg_text.push_back(real_text(v));
        }
        r.loc.file = in.name();
        r.loc.line = static_cast<int>(objs.size() + 1);
        if (r.type == "alias") {
            // Stored as readobj keeps it: no string argument means the modifier index is the
            // object aliased (inherit); one string argument names it, with its own modifier.
            if (!r.rargs.empty() || r.sargs.size() > 1 || (r.sargs.empty() && mod == -1))
                in.fail("object " + std::to_string(objs.size() + 1) + ": bad alias");
            if (r.sargs.empty()) {
                r.alias_of = r.modifier;
                r.modifier = "inherit";
            } else {
                r.alias_of = r.sargs[0];
                r.sargs.clear();
            }
        }
        objs.push_back(std::move(r));
    }
    return objs;
}

// The object indices held in an octree's full nodes (oconv's pre-order: 0 empty, 1 a set of
// objects, 2 eight children). Read without recursion so a deep tree cannot overflow the stack.
std::vector<int64_t> read_octree_tree(BinReader& in, int objsize, const std::string& what) {
    std::vector<int64_t> refs;
    uint64_t pending = 1;
    while (pending > 0) {
        --pending;
        switch (in.byte()) {
        case 0:
            break;
        case 1: {
            int64_t n = in.integer(objsize);
            if (n < 0 || n > 511) in.fail("bad set in the " + what + " (" + std::to_string(n) + " objects)");
            for (int64_t i = 0; i < n; ++i)
                refs.push_back(in.integer(objsize));
            break;
        }
        case 2:
            pending += 8;
            break;
        default:
            in.fail("damaged " + what);
        }
    }
    return refs;
}

} // namespace rt
