// args.cpp: the typed command-line toolkit (args.h).
#include "rtrace_core/args.h"

#include "rtrace_core/error.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rt {

std::optional<double> parse_real(const std::string& s) {
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::optional<long> parse_int(const std::string& s, long lo, long hi) {
    char* end = nullptr;
    errno = 0;
    long v = std::strtol(s.c_str(), &end, 10);
    if (end == s.c_str() || *end || errno == ERANGE || v < lo || v > hi) return std::nullopt;
    return v;
}

const std::string& arg_value(const Args& args, size_t i, size_t k) {
    if (i + k >= args.size()) throw user_error("missing value for option " + args[i]);
    return args[i + k];
}

double real_arg(const Args& args, size_t i, size_t k) {
    const std::string& s = arg_value(args, i, k);
    if (auto v = parse_real(s)) return *v;
    throw user_error("bad number \"" + s + "\" for option " + args[i]);
}

int int_arg(const Args& args, size_t i, size_t k, long lo, long hi) {
    const std::string& s = arg_value(args, i, k);
    if (auto v = parse_int(s, lo, hi)) return static_cast<int>(*v);
    throw user_error("bad integer \"" + s + "\" for option " + args[i]);
}

Color color_arg(const Args& args, size_t i) {
    return {real_arg(args, i, 1), real_arg(args, i, 2), real_arg(args, i, 3)};
}

bool parse_bool_option(const std::string& arg, const std::string& name, bool& value) {
    if (arg.compare(0, name.size(), name) != 0) return false;
    std::string rest = arg.substr(name.size());
    if (rest.empty())
        value = !value;
    else if (rest == "+" || rest == "1")
        value = true;
    else if (rest == "-" || rest == "0")
        value = false;
    else
        return false;
    return true;
}

std::string join_args(const Args& args, size_t first) {
    std::string s;
    for (size_t i = first; i < args.size(); ++i)
        s += (i > first ? " " : "") + args[i];
    return s;
}

namespace {

void refuse(const Args& args, size_t i, const char* what) {
    throw user_error("option " + args[i] + " (" + what + ") is not supported yet");
}

// The formats are the tables' own -defaults lines, never user text.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#pragma GCC diagnostic ignored "-Wformat-security"
template <class... T> std::string format(const char* fmt, T... v) {
    char b[256];
    std::snprintf(b, sizeof b, fmt, v...);
    return b;
}
#pragma GCC diagnostic pop

// A table's number in [e.lo, e.hi], or "bad <noun> "s" for option -x".
double ranged_real(const OptionSpec& e, const Args& args, size_t i) {
    const std::string& s = arg_value(args, i);
    auto v = parse_real(s);
    if (!v || *v < e.lo || *v > e.hi)
        throw user_error("bad " + std::string(e.noun ? e.noun : "number") + " \"" + s +
                         "\" for option " + args[i]);
    return *v;
}
int ranged_int(const OptionSpec& e, const Args& args, size_t i) {
    const long lo = e.lo > -1e9 ? static_cast<long>(std::ceil(e.lo)) : -1000000000L;
    const long hi = e.hi < 1e9 ? static_cast<long>(std::floor(e.hi)) : 1000000000L;
    if (!e.noun) return int_arg(args, i, 1, lo, hi);
    const std::string& s = arg_value(args, i);
    if (auto v = parse_int(s, lo, hi)) return static_cast<int>(*v);
    throw user_error("bad " + std::string(e.noun) + " \"" + s + "\" for option " + args[i]);
}

} // namespace

int parse_table_option(const OptionTable& table, const Args& args, size_t i) {
    const std::string& a = args[i];
    for (const OptionSpec& e : table) {
        if (bool* const* b = std::get_if<bool*>(&e.field)) {
            if (parse_bool_option(a, e.name, **b)) return 0;
            continue;
        }
        if (a != e.name) continue;
        // A refused value is not stored: the options stay as they were.
        if (double* const* d = std::get_if<double*>(&e.field)) {
            const double v = ranged_real(e, args, i);
            if (e.unsupported && v != 0) refuse(args, i, e.unsupported);
            **d = v;
            return 1;
        }
        if (int* const* n = std::get_if<int*>(&e.field)) {
            const int v = ranged_int(e, args, i);
            if (e.unsupported && v != 0) refuse(args, i, e.unsupported);
            **n = v;
            return 1;
        }
        const Color c = color_arg(args, i);
        if (e.unsupported && !c.is_black()) refuse(args, i, e.unsupported);
        *std::get<Color*>(e.field) = c;
        return 3;
    }
    return -1;
}

std::string table_usage(const OptionTable& table) {
    std::string s;
    for (const OptionSpec& e : table) {
        s += std::string("[") + e.name;
        if (!std::holds_alternative<bool*>(e.field))
            s += std::string(" ") +
                 (e.words ? e.words : std::holds_alternative<Color*>(e.field) ? "r g b" : "n");
        s += "]";
    }
    return s;
}

std::string table_defaults(const OptionTable& table) {
    std::string s;
    for (const OptionSpec& e : table) {
        if (bool* const* b = std::get_if<bool*>(&e.field))
            s += format(e.line, **b ? '+' : '-', **b ? e.on : e.off);
        else if (double* const* d = std::get_if<double*>(&e.field))
            s += format(e.line, **d);
        else if (int* const* n = std::get_if<int*>(&e.field))
            s += format(e.line, **n);
        else {
            const Color& c = *std::get<Color*>(e.field);
            s += format(e.line, c.r, c.g, c.b);
        }
    }
    return s;
}

} // namespace rt
