// xform_math.cpp: transform parsing after Radiance's xf.c, and the per-type argument rules of
// xform.c (which reals are points, vectors and lengths).
#include "rtrace_core/xform_math.h"

#include "rtrace_core/error.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_map>

namespace rt {
namespace {

using Mat4 = double[4][4];

// r = a b, summed in multmat4()'s order.
void mult_mat4(Mat4 r, const Mat4 a, const Mat4 b) {
    double t[4][4];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            t[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j];
    std::memcpy(r, t, sizeof(t));
}

// Radiance's isflt()/isint(): a plain decimal number, nothing else ("inf", hex and trailing
// junk are not numbers).
bool parse_real(const std::string& s, double& v) {
    if (s.empty() || s.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(v);
}
bool parse_int(const std::string& s, long& v) {
    if (s.empty() || s.find_first_not_of("0123456789+-") != std::string::npos) return false;
    char* end = nullptr;
    errno = 0;
    v = std::strtol(s.c_str(), &end, 10);
    return end != s.c_str() && *end == '\0' && errno != ERANGE;
}

// True when args[i] is exactly `opt` and is followed by `nreal` numbers.
bool has_reals(const std::vector<std::string>& args, std::size_t i, const char* opt, int nreal,
               double* out) {
    if (args[i] != opt || i + static_cast<std::size_t>(nreal) >= args.size()) return false;
    for (int k = 0; k < nreal; ++k)
        if (!parse_real(args[i + 1 + k], out[k])) return false;
    return true;
}

constexpr double kDegToRad = kPi / 180.0; // xf.c's d2r()

} // namespace

Vec3 Transform::vector(const Vec3& v) const {
    return {v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0],
            v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
            v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2]};
}

Vec3 Transform::point(const Vec3& p) const {
    Vec3 r = vector(p);
    r.x += m[3][0];
    r.y += m[3][1];
    r.z += m[3][2];
    return r;
}

Transform Transform::then(const Transform& next) const {
    Transform r;
    mult_mat4(r.m, m, next.m);
    r.sca = sca * next.sca;
    return r;
}

std::size_t parse_transform(const std::vector<std::string>& args, std::size_t start,
                            Transform& out) {
    out = Transform();
    Transform group; // the options since the last -i
    long count = 1;  // how many times `group` applies
    std::size_t i = start;
    for (; i < args.size() && !args[i].empty() && args[i][0] == '-'; ++i) {
        const std::string& a = args[i];
        Transform step;
        double v[3];
        if (has_reals(args, i, "-t", 3, v)) {
            step.m[3][0] = v[0];
            step.m[3][1] = v[1];
            step.m[3][2] = v[2];
            i += 3;
        } else if ((a == "-rx" || a == "-ry" || a == "-rz") &&
                   has_reals(args, i, a.c_str(), 1, v)) {
            double t = kDegToRad * v[0];
            double c = std::cos(t), s = std::sin(t);
            int p = a[2] == 'x' ? 1 : 0, q = a[2] == 'z' ? 1 : 2; // the rotated plane's axes
            step.m[p][p] = step.m[q][q] = c;
            if (a[2] == 'y') { // xf.c: m[0][2] = -(m[2][0] = sin)
                step.m[2][0] = s;
                step.m[0][2] = -s;
            } else {
                step.m[p][q] = s;
                step.m[q][p] = -s;
            }
            i += 1;
        } else if (has_reals(args, i, "-s", 1, v) && v[0] != 0.0) {
            step.m[0][0] = step.m[1][1] = step.m[2][2] = v[0];
            step.sca = v[0];
            i += 1;
        } else if (a == "-mx" || a == "-my" || a == "-mz") {
            int k = a[2] - 'x';
            step.m[k][k] = -1.0;
            step.sca = -1.0;
        } else if (a == "-i" && i + 1 < args.size()) {
            long n;
            if (!parse_int(args[i + 1], n)) break;
            for (long k = 0; k < count; ++k)
                out = out.then(group);
            count = n;
            group = Transform();
            i += 1;
            continue;
        } else {
            break;
        }
        group = group.then(step);
    }
    for (long k = 0; k < count; ++k)
        out = out.then(group);
    return i;
}

std::string transform_option_problem(const std::vector<std::string>& args, std::size_t i) {
    const std::string& a = args[i];
    auto operands = [&](int n, const char* what) {
        std::string s = a + " needs " + std::to_string(n) + " " + what;
        std::size_t have = args.size() - i - 1;
        if (have == 0) return s + ", found none";
        s += ", found";
        for (std::size_t k = 1; k <= std::min<std::size_t>(n, have); ++k)
            s += " \"" + args[i + k] + "\"";
        return s;
    };
    if (a == "-t") return operands(3, "numbers");
    if (a == "-rx" || a == "-ry" || a == "-rz") return operands(1, "number (degrees)");
    if (a == "-s") {
        double v;
        if (i + 1 < args.size() && parse_real(args[i + 1], v) && v == 0.0)
            return "-s 0 is not a transform (scale factor must not be zero)";
        return operands(1, "number");
    }
    if (a == "-i") return operands(1, "integer");
    return "unknown option \"" + a + "\"";
}

Transform transform_from_args(const std::vector<std::string>& args) {
    Transform t;
    std::size_t end = parse_transform(args, 0, t);
    if (end < args.size())
        throw user_error("bad transform: " + transform_option_problem(args, end));
    return t;
}

namespace {

const std::unordered_map<std::string, SceneTypeInfo>& type_table() {
    using K = XformKind;
    static const std::unordered_map<std::string, SceneTypeInfo> table = {
        // surfaces
        {"source", {K::Source, true, "source"}},
        {"sphere", {K::Sphere, true, "bubble"}},
        {"bubble", {K::Sphere, true, "sphere"}},
        {"polygon", {K::Polygon, true, "polygon"}},
        {"cone", {K::Cone, true, "cup"}},
        {"cup", {K::Cone, true, "cone"}},
        {"cylinder", {K::Cylinder, true, "tube"}},
        {"tube", {K::Cylinder, true, "cylinder"}},
        {"ring", {K::Ring, true, "ring"}},
        {"instance", {K::AddXform, true, "instance"}},
        {"mesh", {K::AddXform, true, "mesh"}},
        // materials
        {"light", {K::Default, false, nullptr}},
        {"illum", {K::Default, false, nullptr}},
        {"glow", {K::Glow, false, nullptr}},
        {"spotlight", {K::Spot, false, nullptr}},
        {"mirror", {K::Default, false, nullptr}},
        {"trans", {K::Default, false, nullptr}},
        {"trans2", {K::Default, false, nullptr}},
        {"metal", {K::Default, false, nullptr}},
        {"metal2", {K::Default, false, nullptr}},
        {"plastic", {K::Default, false, nullptr}},
        {"plastic2", {K::Default, false, nullptr}},
        {"glass", {K::Default, false, nullptr}},
        {"antimatter", {K::Default, false, nullptr}},
        {"dielectric", {K::Dielectric, false, nullptr}},
        {"interface", {K::Interface, false, nullptr}},
        {"mist", {K::Mist, false, nullptr}},
        {"plasfunc", {K::AddXform, false, nullptr}},
        {"metfunc", {K::AddXform, false, nullptr}},
        {"transfunc", {K::AddXform, false, nullptr}},
        {"BRTDfunc", {K::AddXform, false, nullptr}},
        {"plasdata", {K::AddXform, false, nullptr}},
        {"metdata", {K::AddXform, false, nullptr}},
        {"transdata", {K::AddXform, false, nullptr}},
        {"BSDF", {K::AddXform, false, nullptr}},
        {"aBSDF", {K::AddXform, false, nullptr}},
        {"ashik2", {K::AddXform, false, nullptr}},
        {"WGMDfunc", {K::AddXform, false, nullptr}},
        {"prism1", {K::AddXform, false, nullptr}},
        {"prism2", {K::AddXform, false, nullptr}},
        // textures
        {"texfunc", {K::AddXform, false, nullptr}},
        {"texdata", {K::AddXform, false, nullptr}},
        // patterns
        {"colorfunc", {K::AddXform, false, nullptr}},
        {"brightfunc", {K::AddXform, false, nullptr}},
        {"colordata", {K::AddXform, false, nullptr}},
        {"brightdata", {K::AddXform, false, nullptr}},
        {"colorpict", {K::AddXform, false, nullptr}},
        {"colortext", {K::Text, false, nullptr}},
        {"brighttext", {K::Text, false, nullptr}},
        {"spectrum", {K::Default, false, nullptr}},
        {"specfile", {K::Default, false, nullptr}},
        {"specfunc", {K::AddXform, false, nullptr}},
        {"specdata", {K::AddXform, false, nullptr}},
        {"specpict", {K::AddXform, false, nullptr}},
        // mixtures
        {"mixfunc", {K::AddXform, false, nullptr}},
        {"mixdata", {K::AddXform, false, nullptr}},
        {"mixpict", {K::AddXform, false, nullptr}},
        {"mixtext", {K::Text, false, nullptr}},
        {"alias", {K::Alias, false, nullptr}},
    };
    return table;
}

// Levenshtein distance, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
            diag = up;
        }
    }
    return row[b.size()];
}

// The known type nearest to `type` when it is a likely typo, else empty.
std::string nearest_type(const std::string& type) {
    std::string best;
    std::size_t best_d = 3; // at most two edits away
    for (const auto& entry : type_table()) {
        std::size_t d = edit_distance(type, entry.first);
        if (d < best_d || (d == best_d && entry.first < best)) { // ties: first in spelling order
            best_d = d;
            best = entry.first;
        }
    }
    return best;
}

// A mist's string arguments name source surfaces, which -n renames; a word may list several
// joined by '>'.
void rename_sources(std::vector<std::string>& words, const std::string& prefix) {
    for (std::string& w : words) {
        std::string out;
        std::size_t pos = 0;
        while (pos < w.size()) {
            std::size_t gt = w.find('>', pos);
            std::size_t end = gt == std::string::npos ? w.size() : gt + 1;
            out += prefix + "." + w.substr(pos, end - pos);
            pos = end;
        }
        w = out;
    }
}

} // namespace

const SceneTypeInfo* scene_type_info(const std::string& type) {
    auto it = type_table().find(type);
    return it == type_table().end() ? nullptr : &it->second;
}

void transform_record(RawRecord& rec, const RecordXform& x) {
    const SceneTypeInfo* info = scene_type_info(rec.type);
    if (!info) {
        std::string hint = nearest_type(rec.type);
        throw user_error(rec.loc.file, rec.loc.line,
                         "unknown object type \"" + rec.type + "\"" +
                             (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
    }
    const std::string type = rec.type, id = rec.id;
    auto bad = [&](const std::string& why) {
        return user_error(rec.loc.file, rec.loc.line, "bad " + type + " \"" + id + "\": " + why);
    };
    auto need_reals = [&](std::size_t n) {
        if (rec.rargs.size() != n)
            throw bad(std::to_string(rec.rargs.size()) + " real arguments, need " +
                      std::to_string(n));
    };
    auto no_words = [&] {
        if (!rec.sargs.empty()) throw bad("string arguments are not allowed");
        if (!rec.iargs.empty()) throw bad("integer arguments are not allowed");
    };
    std::vector<double>& r = rec.rargs;
    auto get = [&](std::size_t k) { return Vec3(r[k], r[k + 1], r[k + 2]); };
    auto put = [&](std::size_t k, const Vec3& v) {
        r[k] = v.x;
        r[k + 1] = v.y;
        r[k + 2] = v.z;
    };
    const double s = x.xf.scale();
    // Polygons encode their side in vertex order, which a mirror or -I must undo.
    const bool reverse = x.xf.mirrors() != x.invert;

    switch (info->kind) {
    case XformKind::Default:
    case XformKind::Alias:
        break;
    case XformKind::Source:
        no_words();
        need_reals(4);
        put(0, x.xf.vector(get(0))); // xform.c's multv3: the length is irrelevant to a source
        break;
    case XformKind::Sphere:
        no_words();
        need_reals(4);
        put(0, x.xf.point(get(0)));
        r[3] *= s;
        break;
    case XformKind::Polygon: {
        no_words();
        if (r.size() % 3)
            throw bad(std::to_string(r.size()) + " real arguments, need a multiple of 3");
        std::vector<double> out(r.size());
        std::size_t n = r.size();
        for (std::size_t k = 0; k < n; k += 3) {
            Vec3 p = x.xf.point(get(reverse ? n - k - 3 : k));
            out[k] = p.x;
            out[k + 1] = p.y;
            out[k + 2] = p.z;
        }
        r = out;
        break;
    }
    case XformKind::Cone:
    case XformKind::Cylinder: { // two end points and two radii (a cylinder's one)
        const bool cone = info->kind == XformKind::Cone;
        no_words();
        need_reals(cone ? 8 : 7);
        put(0, x.xf.point(get(0)));
        put(3, x.xf.point(get(3)));
        r[6] *= s;
        if (cone) r[7] *= s;
        break;
    }
    case XformKind::Ring: {
        no_words();
        need_reals(8);
        put(0, x.xf.point(get(0)));
        Vec3 n = x.xf.vector(get(3));
        put(3, x.invert ? -n : n);
        r[6] *= s;
        r[7] *= s;
        break;
    }
    case XformKind::AddXform:
        // The new transform follows any already in the string arguments; "-i 1" first closes an
        // iteration those may have left open (as xform.c's addxform()).
        if (!x.xf_args.empty() && x.xf_args[0] != "-i") {
            rec.sargs.push_back("-i");
            rec.sargs.push_back("1");
        }
        rec.sargs.insert(rec.sargs.end(), x.xf_args.begin(), x.xf_args.end());
        break;
    case XformKind::Glow:
        no_words();
        need_reals(4);
        r[3] *= s;
        break;
    case XformKind::Spot:
        no_words();
        need_reals(7);
        put(4, x.xf.vector(get(4)));
        break;
    case XformKind::Dielectric:
        no_words();
        need_reals(5);
        for (int k = 0; k < 3; ++k)
            r[k] = std::pow(r[k], 1.0 / s);
        break;
    case XformKind::Interface:
        no_words();
        need_reals(8);
        for (int k : {0, 1, 2, 4, 5, 6})
            r[k] = std::pow(r[k], 1.0 / s);
        break;
    case XformKind::Mist:
        if (r.size() > 7) throw bad(std::to_string(r.size()) + " real arguments, need at most 7");
        if (r.size() >= 3)
            for (int k = 0; k < 3; ++k)
                r[k] /= s;
        if (!x.id_prefix.empty()) rename_sources(rec.sargs, x.id_prefix);
        break;
    case XformKind::Text:
        if (r.size() < 9) throw bad(std::to_string(r.size()) + " real arguments, need at least 9");
        put(0, x.xf.point(get(0)));
        put(3, x.xf.vector(get(3)));
        put(6, x.xf.vector(get(6)));
        break;
    }

    rec.rarg_text.resize(r.size());
    for (std::size_t k = 0; k < r.size(); ++k) {
        char buf[40];
        std::snprintf(buf, sizeof(buf), "%.17g", r[k]);
        rec.rarg_text[k] = buf;
    }
    if (info->surface) {
        if (!x.new_modifier.empty()) rec.modifier = x.new_modifier;
        if (!x.id_prefix.empty()) rec.id = x.id_prefix + "." + rec.id;
        if (x.invert) rec.type = info->inverse;
    }
}

bool is_transform_option(const std::string& s) {
    static const char* const kOpts[] = {"-t", "-s", "-rx", "-ry", "-rz", "-mx", "-my", "-mz", "-i"};
    for (const char* o : kOpts)
        if (s == o) return true;
    return false;
}

} // namespace rt
