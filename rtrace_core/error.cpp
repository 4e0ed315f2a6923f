// error.cpp: system errors carry the system's reason; messages made printable.
#include "rtrace_core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rt {

Error system_error(const std::string& what) {
    return Error(ErrorKind::System, what + ": " + std::strerror(errno));
}

namespace {

// Length of the UTF-8 sequence starting at s[i] (0: not one): a lead byte and its continuation
// bytes, no overlong forms, surrogates or values past U+10FFFF.
size_t utf8_length(const std::string& s, size_t i) {
    const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned c = b(i);
    size_t n;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
        n = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else {
        return 0;
    }
    if (i + n > s.size()) return 0;
    if (b(i + 1) < lo || b(i + 1) > hi) return 0;
    for (size_t k = 2; k < n; ++k)
        if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
    return n;
}

} // namespace

std::string printable(const std::string& m, bool keep_newlines) {
    std::string out;
    out.reserve(m.size());
    for (size_t i = 0; i < m.size();) {
        const unsigned char c = static_cast<unsigned char>(m[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += m[i++];
            continue;
        }
        if (c >= 0x80) {
            if (size_t n = utf8_length(m, i)) {
                out.append(m, i, n);
                i += n;
                continue;
            }
        }
        if (c == '\n' && keep_newlines) {
            out += '\n';
        } else if (c == '\n') {
            out += "\\n";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c == '\t') {
            out += "\\t";
        } else {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        }
        ++i;
    }
    return out;
}

} // namespace rt
