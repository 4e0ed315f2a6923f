// mat_func.cpp: reading the function materials' arguments as stock's getfunc() does (expressions
// flagged by position, the function file, data coordinates, then the transform) and compiling
// them once, with the variables m_brdf.c and m_wgmdf.c set for the functions.
#include "rtrace_core/mat_func.h"

#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/xform_math.h"

#include <cmath>

namespace rt {
namespace {

std::string chan(int extra) {
    return "$" + std::to_string(cal::kStandardChannels + 1 + extra);
}

// The argument layout of each type: where the file is, which strings are expressions, how many
// real arguments it needs (exactly, or at least), as stock's m_brdf.c, aniso.c, ashikhmin.c and
// m_wgmdf.c check them.
struct Layout {
    const char* type;
    std::size_t file_at;
    unsigned expr_mask; // bit i: string i is an expression
    std::size_t reals;
    bool exact;
};
const Layout kLayouts[] = {
    {"plasfunc", 1, 0, 4, false},     {"metfunc", 1, 0, 4, false},
    {"transfunc", 1, 0, 6, false},    {"plasdata", 2, 0, 4, false},
    {"metdata", 2, 0, 4, false},      {"transdata", 2, 0, 6, false},
    {"BRTDfunc", 9, 0x3F, 9, false},  {"plastic2", 3, 0x7, 6, true},
    {"metal2", 3, 0x7, 6, true},      {"trans2", 3, 0x7, 8, true},
    {"ashik2", 3, 0x7, 8, true},      {"WGMDfunc", 12, 0xEEE, 9, false}};

const Layout* layout_of(const std::string& type) {
    for (const Layout& l : kLayouts)
        if (type == l.type) return &l;
    return nullptr;
}

// Builds the entry list: expressions, and function calls with host-set arguments. A name that
// the files define as a variable is used as it is (stock's funvalue() evaluates a variable and
// ignores the arguments).
class Entries {
  public:
    Entries(cal::CalFiles& files, const std::string& file) : files_(files), file_(file) {}
    int expr(const std::string& e) {
        exprs_.push_back(e);
        return static_cast<int>(exprs_.size()) - 1;
    }
    int call(const std::string& fn, int nargs) {
        if (is_variable(fn)) return expr(fn);
        std::string e = fn + "(";
        for (int i = 0; i < nargs; ++i)
            e += (i ? "," : "") + chan(MatFunc::kArg0 + i);
        return expr(e + ")");
    }
    std::vector<std::string> exprs_;

  private:
    cal::CalFiles& files_;
    std::string file_;
    bool is_variable(const std::string& name) {
        try {
            for (const auto& u : {files_.unit(file_), files_.global()})
                if (u)
                    if (const cal::Definition* d = u->find(name)) return !d->is_function;
        } catch (const Error&) {
            // The compile that follows meets the same problem and names it.
        }
        return false;
    }
};

} // namespace

cal::Context& material_context() {
    thread_local cal::Context ctx;
    return ctx;
}

FuncHit function_hit(const Scene& scene, const Material& m, const Ray& r, bool flip) {
    FuncHit h;
    h.pcol = pattern_color(scene, m, r, &h.pert);
    h.ron = r.hit.normal;
    h.rod = -dot(r.dir, h.ron);
    if (flip && h.rod < 0) {
        h.ron = -h.ron;
        h.rod = -h.rod;
        h.pert = -h.pert;
        h.flipped = true;
    }
    h.tex = dot(h.pert, h.pert) > kFtiny * kFtiny;
    h.pnorm = h.ron;
    h.pdot = h.tex ? perturbed_normal(h.ron, h.rod, h.pert, r.dir, h.pnorm) : h.rod;
    return h;
}

std::string function_material_warning(const Scene& scene) {
    std::uint64_t compute = 0, orient = 0;
    const Material* first = nullptr;
    for (const auto& m : scene.materials) {
        if (!m->func) continue;
        const std::uint64_t c = m->func->compute_errors.load(), o = m->func->bad_orientations.load();
        if ((c || o) && !first) first = m.get();
        compute += c;
        orient += o;
    }
    if (!first) return "";
    std::string w;
    if (compute)
        w = std::to_string(compute) + " function material evaluation" + (compute == 1 ? "" : "s") +
            " met a domain error (that part left out, as stock)";
    if (orient)
        w += (w.empty() ? "" : "; ") + std::to_string(orient) +
             " orientation vector" + (orient == 1 ? "" : "s") +
             " along the normal with unequal roughnesses (both made their mean, as stock)";
    return w + "; the first: " + first->loc.str() + ": " + mat_type_name(first->type) + " \"" +
           first->name + "\"";
}

bool is_function_material(const std::string& type) {
    return layout_of(type) != nullptr;
}

void MatFunc::bind(cal::Context& ctx, const Ray& r, const Vec3& normal, double rdot,
                   const Vec3& pnorm, double pdot, const Color& pcolor) const {
    cal::RayState s;
    s.dir = r.dir;
    s.normal = normal;
    s.point = r.hit.point;
    s.rdot = rdot;
    s.shadow_dist = r.t < kHuge ? r.t : 0;
    s.dist = r.primary_dist();
    pattern.set_ray(ctx, s);
    std::vector<double>& c = ctx.chan;
    const int base = cal::kStandardChannels + 1;
    const Vec3 n = to_function(pnorm);
    c[base + kNxP] = n.x;
    c[base + kNyP] = n.y;
    c[base + kNzP] = n.z;
    c[base + kRdotP] = pdot;
    c[base + kCrP] = pcolor.r;
    c[base + kCgP] = pcolor.g;
    c[base + kCbP] = pcolor.b;
}

void MatFunc::set_args(cal::Context& ctx, const double* a, int n) const {
    const int base = cal::kStandardChannels + 1 + kArg0;
    for (int i = 0; i < n && i < kMaxCallArgs; ++i)
        ctx.chan[static_cast<std::size_t>(base + i)] = a[i];
    ctx.new_evaluation();
}

Vec3 MatFunc::to_function(const Vec3& v) const {
    const Transform& xf = pattern.to_pattern();
    return xf.vector(v) / std::fabs(xf.sca);
}

Vec3 MatFunc::orientation(cal::Context& ctx) const {
    const std::uint64_t before = ctx.warning_count;
    Vec3 v(eval(ctx, u[0]), eval(ctx, u[1]), eval(ctx, u[2]));
    if (ctx.warning_count != before) {
        ctx.warnings.clear();
        compute_errors.fetch_add(1, std::memory_order_relaxed);
        return Vec3();
    }
    return to_world.vector(v);
}

bool MatFunc::constant_zero(int entry) const {
    if (entry < 0) return true;
    if (!pattern.program().is_constant(static_cast<std::size_t>(entry))) return false;
    cal::Context ctx;
    return pattern.eval(ctx, static_cast<std::size_t>(entry)) <= kFtiny;
}

void read_function_material(
    const RawRecord& r, Material& m, PatternSet& patterns,
    const std::function<const PatternModifier*(const std::string&)>& modifier) {
    const Layout& l = *layout_of(r.type);
    const auto& s = r.sargs;
    const auto& a = r.rargs;
    const bool data = r.type == "plasdata" || r.type == "metdata" || r.type == "transdata";
    const std::size_t smin = data ? 4 : l.file_at + 1;
    if (s.size() < smin)
        throw user_error("wrong number of string arguments (" + std::to_string(s.size()) +
                         ", expected at least " + std::to_string(smin) + ")");
    if (!r.iargs.empty())
        throw user_error("wrong number of integer arguments (" + std::to_string(r.iargs.size()) +
                         ")");
    if (l.exact ? a.size() != l.reals : a.size() < l.reals)
        throw user_error("wrong number of real arguments (" + std::to_string(a.size()) +
                         ", expected " + (l.exact ? "" : "at least ") + std::to_string(l.reals) +
                         ")");
    m.color = {a[0], a[1], a[2]};
    if (r.type != "BRTDfunc" && r.type != "ashik2" && r.type != "WGMDfunc") m.spec = a[3];
    if (r.type == "transfunc" || r.type == "transdata") {
        m.trans = a[4];
        m.tspec = a[5];
    }
    if (r.type == "plastic2" || r.type == "metal2" || r.type == "trans2") {
        m.rough = a[4];
        if (a[4] <= kFtiny || a[5] <= kFtiny) throw user_error("roughness too small");
        if (r.type == "trans2") {
            m.trans = a[6];
            m.tspec = a[7];
        }
    }
    auto f = std::make_shared<MatFunc>();
    cal::Pattern::Spec spec;
    spec.file = s[l.file_at];
    std::size_t xf_at = l.file_at + 1;
    while (xf_at < s.size() && !is_transform_option(s[xf_at]))
        ++xf_at;
    spec.xform.assign(s.begin() + static_cast<long>(xf_at), s.end());
    spec.real_args = a;
    spec.source = "expression";
    spec.extra_channels = {"NxP", "NyP", "NzP", "RdotP", "CrP", "CgP", "CbP"};
    for (int i = 0; i < MatFunc::kMaxCallArgs; ++i)
        spec.extra_channels.push_back("`arg " + std::to_string(i));
    Entries e(patterns.files(), spec.file);
    if (r.type == "BRTDfunc") {
        for (int i = 0; i < 3; ++i) {
            f->refl[i] = e.expr(s[static_cast<std::size_t>(i)]);
            f->trans[i] = e.expr(s[static_cast<std::size_t>(i) + 3]);
        }
        for (int i = 0; i < 3; ++i) {
            const std::string& fn = s[static_cast<std::size_t>(6 + i)];
            if (fn == "0") continue; // stock's special case: no directional part
            int same = -1;
            for (int j = 0; j < i; ++j)
                if (fn == s[static_cast<std::size_t>(6 + j)]) same = j;
            if (same >= 0)
                f->brtd_same[i] = same;
            else
                f->brtd[i] = e.call(fn, 4);
        }
    } else if (l.expr_mask == 0x7) {
        for (int i = 0; i < 3; ++i)
            f->u[i] = e.expr(s[static_cast<std::size_t>(i)]);
    } else if (r.type == "WGMDfunc") {
        const int at[6] = {1, 2, 3, 5, 6, 7};
        for (int i = 0; i < 6; ++i)
            f->wg[i] = e.expr(s[static_cast<std::size_t>(at[i])]);
        for (int i = 0; i < 3; ++i)
            f->u[i] = e.expr(s[static_cast<std::size_t>(9 + i)]);
        for (int k = 0; k < 3; ++k) {
            const std::string& name = s[static_cast<std::size_t>(4 * k)];
            f->mod_names[k] = name;
            f->inherit[k] = name == "inherit";
            if (!f->inherit[k] && name != "void") f->mods[k] = modifier(name);
        }
        f->ts_literal_zero = s[5] == "0";
    } else if (data) {
        for (std::size_t i = 3; i < xf_at; ++i)
            f->coords.push_back(e.call(s[i], 4));
        f->value = e.call(s[0], 5);
    } else {
        f->value = e.call(s[0], 4);
    }
    spec.exprs = e.exprs_;
    f->pattern = cal::Pattern::compile(patterns.files(), spec);
    f->to_world = cal::inverse_transform(f->pattern.to_pattern());
    if (r.type == "WGMDfunc")
        for (int k = 0; k < 2; ++k)
            f->wg_zero[k] = f->constant_zero(f->wg[3 * k]);
    if (data) {
        f->data = std::make_shared<const cal::DataFile>(
            cal::DataFile::load(patterns.files().path(), s[1]));
        if (f->data->dimensions() != static_cast<int>(f->coords.size()))
            throw user_error("data file \"" + s[1] + "\" has " +
                             std::to_string(f->data->dimensions()) + " dimensions, the material gives " +
                             std::to_string(f->coords.size()) + " coordinates");
    }
    m.func = std::move(f);
}

} // namespace rt
