// scene.cpp: builds the scene model from lexed records with oconv's rules (latest definition wins
// for what follows, an alias copies the definition current when it is read, void = no modifier).
#include "rtrace_core/scene.h"

#include "rtrace_core/error.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/mat_func.h"
#include "rtrace_core/oconv_tree.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/pattern_mods.h"

#include <algorithm>
#include <map>
#include <sstream>

namespace rt {
namespace {

// Every primitive type name of stock Radiance 6.1 (otypes.h) that we do not render yet.
const char* const kUnsupported[] = {
    "colorpict", "colortext", "brighttext", "spectrum",
    "specfile", "specfunc", "specdata",   "specpict",  "mixfunc",   "mixdata",    "mixpict",
    "mixtext",  "prism1",   "prism2",     "mist",      "BSDF",      "aBSDF"};

struct SurfName {
    const char* name;
    SurfType type;
};
const SurfName kSurfNames[] = {
    {"polygon", SurfType::Polygon}, {"sphere", SurfType::Sphere}, {"bubble", SurfType::Bubble},
    {"cone", SurfType::Cone},       {"cup", SurfType::Cup},       {"cylinder", SurfType::Cylinder},
    {"tube", SurfType::Tube},       {"ring", SurfType::Ring},     {"source", SurfType::Source}};
// Each material type with its arguments: at most max_strings strings (mirror's and illum's
// optional alternate material), no integers, and one of the real counts (0: none).
struct MatName {
    const char* name;
    MatType type;
    size_t max_strings;
    size_t reals[2];
};
const MatName kMatNames[] = {
    {"plastic", MatType::Plastic, 0, {5, 0}},     {"metal", MatType::Metal, 0, {5, 0}},
    {"trans", MatType::Trans, 0, {7, 0}},         {"mirror", MatType::Mirror, 1, {3, 0}},
    {"glass", MatType::Glass, 0, {3, 4}},         {"dielectric", MatType::Dielectric, 0, {5, 0}},
    {"interface", MatType::Interface, 0, {8, 0}}, {"light", MatType::Light, 0, {3, 0}},
    {"illum", MatType::Illum, 1, {3, 0}},         {"glow", MatType::Glow, 0, {4, 0}},
    {"spotlight", MatType::Spotlight, 0, {7, 0}}, {"antimatter", MatType::Antimatter, 511, {0, 0}},
    // The function materials: their arguments are checked by read_function_material().
    {"plasfunc", MatType::PlasFunc, 0, {0, 0}},   {"metfunc", MatType::MetFunc, 0, {0, 0}},
    {"transfunc", MatType::TransFunc, 0, {0, 0}}, {"plasdata", MatType::PlasData, 0, {0, 0}},
    {"metdata", MatType::MetData, 0, {0, 0}},     {"transdata", MatType::TransData, 0, {0, 0}},
    {"BRTDfunc", MatType::BrtdFunc, 0, {0, 0}},   {"plastic2", MatType::Plastic2, 0, {0, 0}},
    {"metal2", MatType::Metal2, 0, {0, 0}},       {"trans2", MatType::Trans2, 0, {0, 0}},
    {"ashik2", MatType::Ashik2, 0, {0, 0}},       {"WGMDfunc", MatType::WgmdFunc, 0, {0, 0}}};

int edit_distance(const std::string& a, const std::string& b) {
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j)
        prev[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = static_cast<int>(i);
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string did_you_mean(const std::string& t) {
    std::string best;
    int bd = 3;
    auto consider = [&](const char* n) {
        int d = edit_distance(t, n);
        if (d < bd) {
            bd = d;
            best = n;
        }
    };
    for (auto& s : kSurfNames)
        consider(s.name);
    for (auto& m : kMatNames)
        consider(m.name);
    for (auto* u : kUnsupported)
        consider(u);
    for (auto* p : {"brightfunc", "colorfunc", "brightdata", "colordata", "texfunc", "texdata"})
        consider(p);
    consider("alias");
    return best.empty() ? "" : " (did you mean \"" + best + "\"?)";
}

// A reflectance or transmittance above 1 (a material that gives out more light than it receives):
// which real argument is the first such, for the scene warning. Emitters may have any radiance.
struct NonPhysical {
    size_t arg;
    const char* what;
};
const NonPhysical* non_physical(MatType t, const std::vector<double>& a) {
    static const NonPhysical kColour[] = {{0, "colour"}, {1, "colour"}, {2, "colour"}};
    static const NonPhysical kSpec = {3, "specularity"};
    static const NonPhysical kTrans[] = {{5, "transmissivity"},
                                         {6, "transmitted specular fraction"}};
    static const NonPhysical kOutside[] = {
        {4, "outside colour"}, {5, "outside colour"}, {6, "outside colour"}};
    std::vector<const NonPhysical*> checks;
    switch (t) {
    case MatType::Plastic:
    case MatType::Metal:
    case MatType::Trans:
        for (auto& c : kColour)
            checks.push_back(&c);
        checks.push_back(&kSpec);
        if (t == MatType::Trans)
            for (auto& c : kTrans)
                checks.push_back(&c);
        break;
    case MatType::Mirror:
    case MatType::Glass:
    case MatType::Dielectric:
    case MatType::Interface:
        for (auto& c : kColour)
            checks.push_back(&c);
        if (t == MatType::Interface)
            for (auto& c : kOutside)
                checks.push_back(&c);
        break;
    default:
        break;
    }
    for (const NonPhysical* c : checks)
        if (c->arg < a.size() && a[c->arg] > 1) return c;
    return nullptr;
}

class Builder {
  public:
    explicit Builder(Scene& s, const SceneReadOptions& opt = {}) : scene_(s), opt_(opt) {}
    void add(RawRecord&& r);

  private:
    Scene& scene_;
    SceneReadOptions opt_; // for the files instances and meshes read
    std::map<std::string, const Material*> mods_; // current definition of each modifier name
    std::map<std::string, bool> is_surface_;
    std::map<std::string, const PatternModifier*> patterns_; // current pattern of each name

    [[noreturn]] void fail(const RawRecord& r, const std::string& what) {
        throw user_error(r.loc.file, r.loc.line, r.type + " \"" + r.id + "\": " + what);
    }
    void warn(const RawRecord& r, const std::string& what) {
        scene_.warnings.push_back(printable(r.loc.str() + ": " + r.type + " \"" + r.id + "\"" + what));
    }
    void check_args(const RawRecord& r, size_t smin, size_t smax,
                    std::initializer_list<size_t> nreal);
    const PatternModifier* check_material_modifier(const RawRecord& r, const std::string& mod);
    void add_pattern(const RawRecord& r);
    bool material_mixture(const RawRecord& r, const PatternModifier* next);
    const Material* lookup_alt(const RawRecord& r, const std::string& name);
    void material_args(const RawRecord& r, Material& m);
    void add_material(const RawRecord& r, const MatName& mn);
    void add_alias(const RawRecord& r);
    void add_antimatter(const RawRecord& r, Material& m);
    void function_material(const RawRecord& r, Material& m);
    void add_placed(const RawRecord& r);
    bool polygon_args(const RawRecord& r, Surface& s);
    void surface_args(const RawRecord& r, Surface& s);
    void add_surface(const RawRecord& r, SurfType t);
};

void Builder::add(RawRecord&& r) {
    if (r.is_alias()) return add_alias(r);
    if (r.type == "instance" || r.type == "mesh") return add_placed(r);
    for (auto& s : kSurfNames)
        if (r.type == s.name) return add_surface(r, s.type);
    for (auto& m : kMatNames)
        if (r.type == m.name) return add_material(r, m);
    if (PatternSet::is_pattern_type(r.type)) return add_pattern(r);
    for (auto* u : kUnsupported)
        if (r.type == u)
            throw user_error(r.loc.file, r.loc.line,
                             "type \"" + r.type + "\" (" + r.id + ") is not supported yet");
    throw user_error(r.loc.file, r.loc.line,
                     "unknown type \"" + r.type + "\"" + did_you_mean(r.type));
}

void Builder::check_args(const RawRecord& r, size_t smin, size_t smax,
                         std::initializer_list<size_t> nreal) {
    if (r.sargs.size() < smin || r.sargs.size() > smax)
        fail(r, "wrong number of string arguments (" + std::to_string(r.sargs.size()) + ")");
    if (!r.iargs.empty())
        fail(r, "wrong number of integer arguments (" + std::to_string(r.iargs.size()) + ")");
    for (size_t n : nreal)
        if (r.rargs.size() == n) return;
    std::string want;
    for (size_t n : nreal)
        want += (want.empty() ? "" : " or ") + std::to_string(n);
    fail(r, "wrong number of real arguments (" + std::to_string(r.rargs.size()) + ", expected " +
                want + ")");
}

// A material's own modifier: void or a pattern (textures and mixtures are not supported yet).
// Returns the pattern chain.
const PatternModifier* Builder::check_material_modifier(const RawRecord& r,
                                                        const std::string& mod) {
    if (mod == "void") return nullptr;
    auto p = patterns_.find(mod);
    if (p != patterns_.end()) return p->second;
    auto it = mods_.find(mod);
    if (it == mods_.end()) fail(r, "undefined modifier \"" + mod + "\"");
    fail(r, "modifier \"" + mod + "\" on a material (textures, mixtures) is not supported yet");
}

// A pattern (pattern_mods.h), compiled now; its own modifier is void or another pattern.
void Builder::add_pattern(const RawRecord& r) {
    const PatternModifier* next = nullptr;
    const Material* base = nullptr; // a material the pattern modifies (stock's chain order)
    if (r.modifier != "void") {
        auto p = patterns_.find(r.modifier);
        if (p == patterns_.end()) {
            auto m = mods_.find(r.modifier);
            if (m == mods_.end()) fail(r, "undefined modifier \"" + r.modifier + "\"");
            base = m->second;
            if (base->type == MatType::Antimatter)
                fail(r, "modifier \"" + r.modifier + "\" of a pattern is an antimatter");
            next = base->pattern; // the material's own patterns, then this one
        } else {
            next = p->second;
        }
    }
    if (!scene_.patterns) scene_.patterns = std::make_shared<PatternSet>();
    if (!base && material_mixture(r, next)) return;
    if (base) {
        // "mat brightfunc p" used by a surface: stock applies p, then shades with mat (and mat's
        // own modifiers): the surface's material is mat with p added to its chain. In front of a
        // mixture of materials, p reaches both of its materials.
        auto with_pattern = [&](const Material& m) {
            auto d = std::make_unique<Material>(m);
            if (m.type != MatType::Mixture) d->pattern = scene_.patterns->add(r, m.pattern);
            d->name = r.id;
            d->loc = r.loc;
            d->index = static_cast<int>(scene_.materials.size());
            scene_.materials.push_back(std::move(d));
            return scene_.materials.back().get();
        };
        Material* m = with_pattern(*base);
        if (base->type == MatType::Mixture) {
            if (base->mix_fore) m->mix_fore = with_pattern(*base->mix_fore);
            if (base->mix_back) m->mix_back = with_pattern(*base->mix_back);
        }
        mods_[r.id] = m;
        patterns_.erase(r.id);
        return;
    }
    // A mixture's two modifiers: patterns defined before it.
    auto lookup = [this](const std::string& name) -> const PatternModifier* {
        auto p = patterns_.find(name);
        if (p != patterns_.end()) return p->second;
        if (mods_.count(name))
            throw Error(ErrorKind::User, "modifier \"" + name +
                                             "\" is a material, the other side a pattern (a "
                                             "mixture mixes two materials or two patterns)");
        throw Error(ErrorKind::User, "undefined modifier \"" + name + "\"");
    };
    patterns_[r.id] = scene_.patterns->add(r, next, lookup);
    mods_.erase(r.id); // the latest definition of a name wins
}

// A mixture whose sides are materials (or void) is a material itself (mat_mixture.cpp): the
// pattern gives its coefficient. Returns false for any other record.
bool Builder::material_mixture(const RawRecord& r, const PatternModifier* next) {
    const bool mixture = r.type == "mixfunc" || r.type == "mixdata" || r.type == "mixpict" ||
                         r.type == "mixtext";
    if (!mixture || r.sargs.size() < 2) return false;
    const std::string names[2] = {r.sargs[0], r.sargs[1]};
    const Material* side[2] = {nullptr, nullptr};
    bool any = false;
    for (int k = 0; k < 2; ++k) {
        if (names[k] == "void") continue;
        auto it = mods_.find(names[k]);
        if (it == mods_.end()) {
            if (!patterns_.count(names[k])) fail(r, "undefined modifier \"" + names[k] + "\"");
            return false; // a pattern: the pattern reader takes it (or says what is wrong)
        }
        side[k] = it->second;
        any = true;
    }
    if (!any) return false; // void and void: a mixture of patterns
    for (int k = 0; k < 2; ++k) {
        if (side[k] && side[k]->is_emitter())
            fail(r, "material \"" + names[k] + "\" emits light: a mixture of light sources is "
                    "not supported yet");
        if (side[k] && side[k]->type == MatType::Antimatter)
            fail(r, "antimatter \"" + names[k] + "\" cannot be mixed");
    }
    if (next)
        fail(r, "a pattern in front of a mixture of materials (\"" + r.modifier +
                    "\") is not supported yet");
    auto lookup = [](const std::string&) -> const PatternModifier* { return nullptr; };
    auto m = std::make_unique<Material>();
    m->type = MatType::Mixture;
    m->name = r.id;
    m->loc = r.loc;
    m->color = Color(1, 1, 1);
    m->mix_fore = side[0];
    m->mix_back = side[1];
    m->mix = scene_.patterns->add(r, nullptr, lookup);
    m->index = static_cast<int>(scene_.materials.size());
    mods_[r.id] = m.get();
    patterns_.erase(r.id);
    scene_.materials.push_back(std::move(m));
    return true;
}

const Material* Builder::lookup_alt(const RawRecord& r, const std::string& name) {
    if (name == "void") return nullptr;
    auto it = mods_.find(name);
    if (it == mods_.end()) fail(r, "undefined alternate material \"" + name + "\"");
    return it->second;
}

// A material's arguments after their count is checked: every type's reals start with its colour;
// mirror and illum take an optional alternate material as their one string.
void Builder::material_args(const RawRecord& r, Material& m) {
    const auto& a = r.rargs;
    m.color = {a[0], a[1], a[2]};
    switch (m.type) {
    case MatType::Plastic:
    case MatType::Metal:
    case MatType::Trans:
        m.spec = a[3];
        m.rough = a[4];
        if (m.type == MatType::Trans) {
            m.trans = a[5];
            m.tspec = a[6];
        }
        break;
    case MatType::Glass:
        if (a.size() == 4) m.rindex = a[3];
        break;
    case MatType::Dielectric:
    case MatType::Interface:
        m.rindex = a[3];
        if (m.type == MatType::Dielectric) m.hartmann = a[4];
        if (m.type == MatType::Interface) {
            m.color2 = {a[4], a[5], a[6]};
            m.rindex2 = a[7];
        }
        break;
    case MatType::Glow:
        m.maxrad = a[3];
        break;
    case MatType::Spotlight:
        m.spot_angle = a[3];
        m.spot_dir = {a[4], a[5], a[6]};
        if (!(m.spot_angle > 0 && m.spot_angle <= 360)) fail(r, "bad spotlight angle");
        if (length(m.spot_dir) == 0) fail(r, "zero spotlight direction");
        break;
    default: // mirror, light, illum: the colour only
        break;
    }
    if (!r.sargs.empty()) { // mirror, illum
        m.has_alt = true;
        m.alt = lookup_alt(r, r.sargs[0]);
    }
}

void Builder::add_material(const RawRecord& r, const MatName& mn) {
    const PatternModifier* pattern = check_material_modifier(r, r.modifier);
    if (is_function_material(r.type)) {
        if (!scene_.patterns) scene_.patterns = std::make_shared<PatternSet>();
    } else if (mn.reals[1])
        check_args(r, 0, mn.max_strings, {mn.reals[0], mn.reals[1]});
    else
        check_args(r, 0, mn.max_strings, {mn.reals[0]});
    const MatType t = mn.type;
    auto m = std::make_unique<Material>();
    m->type = t;
    m->name = r.id;
    m->loc = r.loc;
    m->sargs = r.sargs;
    m->rargs = r.rargs;
    m->pattern = pattern;
    if (t == MatType::Antimatter)
        add_antimatter(r, *m);
    else if (is_function_material(r.type))
        function_material(r, *m);
    else
        material_args(r, *m);
    for (int c = 0; c < 3; ++c)
        if (m->color[c] < 0 && t != MatType::Light && t != MatType::Glow)
            warn(r, ": negative colour");
    if (const NonPhysical* np = non_physical(t, r.rargs))
        warn(r, std::string(": ") + np->what + " " + r.rarg_text[np->arg] +
                    " is above 1, non-physical (light grows at every bounce; the render may be "
                    "slow)");
    m->index = static_cast<int>(scene_.materials.size());
    mods_[r.id] = m.get();
    patterns_.erase(r.id);
    scene_.materials.push_back(std::move(m));
}

// m_clip()'s rules: at least one modifier; names that are void or unknown (a warning) are
// skipped; the first one (when not void) is also the material of the cut.
void Builder::add_antimatter(const RawRecord& r, Material& m) {
    if (r.sargs.empty()) fail(r, "wrong number of string arguments (0)");
    for (size_t i = 0; i < r.sargs.size(); ++i) {
        if (r.sargs[i] == "void") continue;
        auto it = mods_.find(r.sargs[i]);
        if (it == mods_.end()) {
            warn(r, ": unknown modifier \"" + r.sargs[i] + "\"");
            continue;
        }
        if (i == 0) m.clip_face = it->second;
        if (std::find(m.clips.begin(), m.clips.end(), it->second) == m.clips.end())
            m.clips.push_back(it->second);
    }
}

// A function material (mat_func.h); WGMDfunc's own modifiers are patterns (or void, inherit).
void Builder::function_material(const RawRecord& r, Material& m) {
    auto modifier = [&](const std::string& name) -> const PatternModifier* {
        auto p = patterns_.find(name);
        if (p != patterns_.end()) return p->second;
        if (mods_.count(name)) fail(r, "modifier \"" + name + "\" is a material, not a pattern");
        fail(r, "undefined modifier \"" + name + "\"");
    };
    try {
        read_function_material(r, m, *scene_.patterns, modifier);
    } catch (const Error& e) {
        const std::string where = r.loc.str() + ": ";
        if (std::string(e.what()).compare(0, where.size(), where) == 0) throw;
        throw Error(e.kind(), where + r.type + " \"" + r.id + "\": " + e.what());
    }
}

// An instance of an octree or a mesh (instance.cpp), with its modifier (void allowed).
void Builder::add_placed(const RawRecord& r) {
    const Material* m = nullptr;
    if (r.modifier != "void") {
        auto it = mods_.find(r.modifier);
        if (it == mods_.end()) fail(r, "undefined modifier \"" + r.modifier + "\"");
        m = it->second;
    }
    add_instance(scene_, r, m, opt_);
    is_surface_[r.id] = true;
}

void Builder::add_alias(const RawRecord& r) {
    auto it = mods_.find(r.alias_of);
    if (auto p = patterns_.find(r.alias_of); p != patterns_.end() && it == mods_.end()) {
        if (r.modifier != "inherit")
            fail(r, "an alias of a pattern with a modifier of its own is not supported yet");
        patterns_[r.id] = p->second;
        mods_.erase(r.id);
        return;
    }
    if (it == mods_.end()) {
        if (is_surface_.count(r.alias_of))
            throw user_error(r.loc.file, r.loc.line,
                             "alias \"" + r.id + "\": \"" + r.alias_of +
                                 "\" is a surface, not a modifier");
        throw user_error(r.loc.file, r.loc.line,
                         "alias \"" + r.id + "\": undefined modifier \"" + r.alias_of + "\"");
    }
    auto m = std::make_unique<Material>(*it->second);
    if (r.modifier != "inherit") m->pattern = check_material_modifier(r, r.modifier);
    m->name = r.id;
    m->loc = r.loc;
    m->index = static_cast<int>(scene_.materials.size());
    mods_[r.id] = m.get();
    patterns_.erase(r.id);
    scene_.materials.push_back(std::move(m));
}

// A polygon's vertices, area, plane and planarity; false (with a warning) for zero area.
bool Builder::polygon_args(const RawRecord& r, Surface& s) {
    const auto& a = r.rargs;
    if (!r.sargs.empty() || !r.iargs.empty())
        fail(r, "polygon takes no string or integer arguments");
    if (a.size() < 9 || a.size() % 3 != 0)
        fail(r, "wrong number of real arguments (" + std::to_string(a.size()) +
                    ", expected 3 per vertex, at least 9)");
    for (size_t i = 0; i < a.size(); i += 3)
        s.verts.push_back({a[i], a[i + 1], a[i + 2]});
    // Newell's method: the area vector of a planar (possibly concave) polygon.
    Vec3 n, c;
    for (size_t i = 0; i < s.verts.size(); ++i) {
        const Vec3& p = s.verts[i];
        const Vec3& q = s.verts[(i + 1) % s.verts.size()];
        n += cross(p - s.verts[0], q - s.verts[0]);
        c += p;
    }
    c = c / static_cast<double>(s.verts.size());
    s.area = 0.5 * length(n);
    if (s.area <= 0) {
        warn(r, " has zero area, ignored");
        return false;
    }
    s.normal = normalized(n);
    s.offset = dot(s.normal, c);
    double maxdev = 0, ext = 0;
    for (auto& v : s.verts) {
        maxdev = std::max(maxdev, std::fabs(dot(s.normal, v) - s.offset));
        ext = std::max(ext, length(v - c));
    }
    if (maxdev > 1e-3 * ext) warn(r, " is not planar");
    return true;
}

// The arguments of the surface types other than polygon.
void Builder::surface_args(const RawRecord& r, Surface& s) {
    const auto& a = r.rargs;
    switch (s.type) {
    case SurfType::Polygon:
        break;
    case SurfType::Sphere:
    case SurfType::Bubble:
        check_args(r, 0, 0, {4});
        s.p0 = {a[0], a[1], a[2]};
        s.r0 = a[3];
        if (!(s.r0 > 0)) fail(r, "illegal radius " + r.rarg_text[3]);
        break;
    case SurfType::Cone:
    case SurfType::Cup:
    case SurfType::Cylinder:
    case SurfType::Tube: { // two end points and their radii (a cylinder's one for both)
        const bool cone = s.type == SurfType::Cone || s.type == SurfType::Cup;
        check_args(r, 0, 0, {cone ? 8u : 7u});
        s.p0 = {a[0], a[1], a[2]};
        s.p1 = {a[3], a[4], a[5]};
        s.r0 = a[6];
        s.r1 = a[cone ? 7 : 6];
        if (cone && (s.r0 < 0 || s.r1 < 0 || (s.r0 == 0 && s.r1 == 0))) fail(r, "illegal radii");
        if (!cone && !(s.r0 > 0)) fail(r, "illegal radius " + r.rarg_text[6]);
        if (length(s.p1 - s.p0) == 0) fail(r, "zero length");
        break;
    }
    case SurfType::Ring:
        check_args(r, 0, 0, {8});
        s.p0 = {a[0], a[1], a[2]};
        s.normal = {a[3], a[4], a[5]};
        s.r0 = a[6];
        s.r1 = a[7];
        if (normalize(s.normal) == 0) fail(r, "zero normal");
        if (s.r0 > s.r1) std::swap(s.r0, s.r1);
        if (s.r0 < 0 || s.r1 <= s.r0) fail(r, "illegal radii");
        s.offset = dot(s.normal, s.p0);
        s.area = kPi * (s.r1 * s.r1 - s.r0 * s.r0);
        break;
    case SurfType::Source:
        check_args(r, 0, 0, {4});
        s.p0 = {a[0], a[1], a[2]};
        s.r0 = a[3];
        if (normalize(s.p0) == 0) fail(r, "zero direction");
        if (!(s.r0 > 0 && s.r0 <= 360)) fail(r, "illegal angle " + r.rarg_text[3]);
        break;
    }
}

void Builder::add_surface(const RawRecord& r, SurfType t) {
    Surface s;
    s.type = t;
    s.name = r.id;
    s.loc = r.loc;
    s.object = r.object;
    if (r.modifier == "void") fail(r, "surface has no material (modifier void)");
    auto it = mods_.find(r.modifier);
    if (it == mods_.end()) fail(r, "undefined modifier \"" + r.modifier + "\"");
    s.mat = it->second;
    if (t == SurfType::Polygon && !polygon_args(r, s)) return;
    surface_args(r, s);
    if (s.mat->is_emitter() &&
        (t == SurfType::Cone || t == SurfType::Cup || t == SurfType::Tube || t == SurfType::Bubble))
        fail(r, "illegal material \"" + s.mat->name + "\" (" + mat_type_name(s.mat->type) +
                    " on a " + surf_type_name(t) + " cannot be a light source)");
    is_surface_[r.id] = true;
    s.index = static_cast<int>(scene_.surfaces.size());
    scene_.surfaces.push_back(std::move(s));
}
// The scene cube: a loose box about every finite surface (each surface's centre grown by its
// largest radius), as the ambient octree's bounds.
void finish(Scene& scene) {
    Vec3 lo(kHuge, kHuge, kHuge), hi(-kHuge, -kHuge, -kHuge);
    bool any = false;
    for (auto& s : scene.surfaces) {
        if (s.type == SurfType::Source) continue;
        any = true;
        if (s.type == SurfType::Polygon) {
            for (auto& v : s.verts)
                grow_box(lo, hi, v);
            continue;
        }
        const bool ends = s.type != SurfType::Sphere && s.type != SurfType::Bubble &&
                          s.type != SurfType::Ring; // cones, cups, cylinders, tubes
        const double rr = s.type == SurfType::Ring ? s.r1 : ends ? std::max(s.r0, s.r1) : s.r0;
        const Vec3 r(rr, rr, rr);
        grow_box(lo, hi, s.p0 - r);
        grow_box(lo, hi, s.p0 + r);
        if (ends) {
            grow_box(lo, hi, s.p1 - r);
            grow_box(lo, hi, s.p1 + r);
        }
    }
    for (auto& in : scene.instances) { // their world bounds
        if (in->lo.x > in->hi.x) continue;
        grow_box(lo, hi, in->lo);
        grow_box(lo, hi, in->hi);
        any = true;
    }
    if (!any) {
        lo = Vec3(-1, -1, -1);
        hi = Vec3(1, 1, 1);
    }
    double size = std::max(hi.x - lo.x, std::max(hi.y - lo.y, hi.z - lo.z));
    if (size <= 0) size = 1;
    scene.cube_min = lo;
    scene.cube_size = size;
}

LexOptions lex_options(const SceneReadOptions& opt) {
    LexOptions lo;
    lo.tools_dir = opt.tools_dir;
    if (!opt.allow_commands)
        lo.on_command = [](const std::string& cmd, const SourceLoc& at) {
            throw user_error(at.file, at.line, "commands are not allowed here: !" + cmd);
        };
    return lo;
}

} // namespace

const char* surf_type_name(SurfType t) {
    for (auto& s : kSurfNames)
        if (s.type == t) return s.name;
    return "?";
}
const char* mat_type_name(MatType t) {
    if (t == MatType::Mixture) return "mixture";
    for (auto& m : kMatNames)
        if (m.type == t) return m.name;
    return "?";
}

Scene read_scene(const std::vector<std::string>& files, const SceneReadOptions& opt) {
    Scene scene;
    Builder b(scene, opt);
    LexOptions lo = lex_options(opt);
    // Scene files' records numbered as oconv numbers its objects (every record, modifiers
    // included, in the order read), for the tree it would build (oconv_tree.h).
    int64_t next_object = 0;
    bool octree_read = false;
    for (auto& f : files) {
        size_t records = 0;
        RecordSink sink = [&](RawRecord&& r) {
            ++records;
            b.add(std::move(r));
        };
        RecordSink numbered = [&](RawRecord&& r) {
            r.object = next_object++;
            sink(std::move(r));
        };
        if (!f.empty() && f[0] == '!') { // a command, as oconv takes one: its output is the scene
            std::istringstream line(f + "\n");
            lex_scene(line, f, lo, numbered);
        } else if (f != "-" && is_octree_file(f)) {
            // An octree made by oconv: the records it holds or names (numbered by it), and (as
            // the only input) its tree, for stock's order of the objects along a ray (ties).
            auto tree = files.size() == 1 ? std::make_shared<OctreeOrder>() : nullptr;
            read_octree(f, lo, sink, tree.get());
            scene.octree = tree;
            octree_read = true;
        } else {
            lex_scene_file(f, lo, numbered);
        }
        if (records == 0) // as oconv warns: a wrong file name or a failed generator, likely
            scene.warnings.push_back(printable(f == "-" ? "<stdin>" : f) + ": empty file");
        scene.files.push_back(f);
    }
    finish(scene);
    if (!octree_read) scene.oconv_tree = std::make_shared<LazyOconvTree>();
    return scene;
}

Scene read_scene_text(const std::string& text, const std::string& name,
                      const SceneReadOptions& opt) {
    Scene scene;
    Builder b(scene, opt);
    LexOptions lo = lex_options(opt);
    std::istringstream in(text);
    size_t records = 0;
    lex_scene(in, name, lo, [&](RawRecord&& r) {
        r.object = static_cast<int64_t>(records++); // as read_scene numbers a scene file's
        b.add(std::move(r));
    });
    if (records == 0) scene.warnings.push_back(printable(name) + ": empty file");
    scene.files.push_back(name);
    finish(scene);
    scene.oconv_tree = std::make_shared<LazyOconvTree>();
    return scene;
}

Scene scene_from_records(std::vector<RawRecord> records, const std::string& name,
                         const SceneReadOptions& opt) {
    Scene scene;
    Builder b(scene, opt);
    for (auto& r : records)
        b.add(std::move(r));
    scene.files.push_back(name);
    finish(scene);
    return scene;
}

} // namespace rt
