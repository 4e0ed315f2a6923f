// pattern_mods.cpp: reading pattern and texture records as stock's getfunc() does (expressions,
// file, transform in the string arguments; the real arguments are arg(1)..) and evaluating chains.
#include "rtrace_core/pattern_mods.h"

#include "rtrace_core/cal/cal_program.h"
#include "rtrace_core/error.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/text_pattern.h"
#include "rtrace_core/xform_math.h"

#include <cmath>

namespace rt {

namespace {

// Per-thread evaluation state: a Context belongs to one thread and is rebound as patterns
// change, so no lock is taken while rendering.
cal::Context& thread_context() {
    thread_local cal::Context ctx;
    return ctx;
}

// One hit's chain being evaluated: a number for it in the thread's context (Context::hit), so
// that the chain's patterns share the channels one of them filled; the caller's number again
// after (a chain inside another's evaluation).
class HitScope {
  public:
    explicit HitScope(cal::Context& ctx = thread_context()) : ctx_(ctx), saved_(ctx_.hit) {
        thread_local std::uint64_t hits = 0;
        ctx_.hit = ++hits;
    }
    ~HitScope() { ctx_.hit = saved_; }
    HitScope(const HitScope&) = delete;
    HitScope& operator=(const HitScope&) = delete;

  private:
    cal::Context& ctx_;
    std::uint64_t saved_;
};

// A texture's displacement (entries first..first+2, pattern space) added to pert in world space
// (through the object's frame inside instances), divided by the transforms' scale as stock does.
void add_perturbation(const PatternModifier& m, cal::Context& ctx, std::size_t first,
                      const ObjectFrame* frame, Vec3& pert) {
    double v[3];
    m.pattern.eval(ctx, first, 3, v);
    Vec3 d(v[0], v[1], v[2]);
    d = m.world_identity ? cal::identity_vector(d) / 1.0
                         : m.to_world.vector(d) / std::fabs(m.to_world.sca);
    if (frame) d = frame->to_world.vector(d) / std::fabs(frame->to_world.sca);
    pert += d;
}

} // namespace

PatternSet::PatternSet(cal::SearchPath path) : files_(std::move(path)) {}

int PatternSet::arity(const std::string& file, const std::string& fn) {
    try {
        for (const auto& u : {files_.unit(file), files_.global()})
            if (u)
                if (const cal::Definition* d = u->find(fn); d && d->is_function)
                    return static_cast<int>(d->params.size());
    } catch (const Error&) {
        // The compile that follows meets the same problem and names it.
    }
    return 1; // built-ins of one argument, or undefined (the compile names it)
}

bool PatternSet::is_pattern_type(const std::string& t) {
    for (const char* p : {"brightfunc", "colorfunc", "brightdata", "colordata", "colorpict",
                          "texfunc", "texdata", "brighttext", "colortext", "mixfunc", "mixdata",
                          "mixpict", "mixtext"})
        if (t == p) return true;
    return false;
}

const PatternModifier* PatternSet::add(const RawRecord& r, const PatternModifier* next,
                                       const Lookup& lookup) {
    auto m = std::make_unique<PatternModifier>();
    m->type = r.type;
    m->name = r.id;
    m->loc = r.loc;
    m->next = next;
    std::string where = r.loc.str() + ": " + r.type + " \"" + r.id + "\": ";
    auto ends_with = [&](const char* tail) {
        std::size_t n = std::char_traits<char>::length(tail);
        return r.type.size() >= n && r.type.compare(r.type.size() - n, n, tail) == 0;
    };
    try {
        if (!r.iargs.empty()) throw Error(ErrorKind::User, "takes no integer arguments");
        std::size_t first = 0;
        if (r.type.compare(0, 3, "mix") == 0) { // foremod backmod, then the type's own
            if (r.sargs.size() < 2) throw Error(ErrorKind::User, "too few string arguments");
            for (int i = 0; i < 2; ++i) {
                const std::string& name = r.sargs[static_cast<std::size_t>(i)];
                const PatternModifier* p = name == "void" || !lookup ? nullptr : lookup(name);
                (i == 0 ? m->fore : m->back) = p;
            }
            first = 2;
        }
        if (ends_with("text"))
            read_text(*m, r);
        else
            read_function(*m, r, first);
    } catch (const Error& e) {
        throw Error(e.kind(), where + e.what());
    }
    m->texture = m->kind == PatternModifier::Kind::TexFunc ||
                 m->kind == PatternModifier::Kind::TexData;
    for (const PatternModifier* p : {next, m->fore, m->back})
        m->texture = m->texture || (p && p->texture);
    using Kind = PatternModifier::Kind;
    if ((m->kind == Kind::BrightFunc || m->kind == Kind::ColorFunc || m->kind == Kind::TexFunc) &&
        (!next || !next->flat.empty())) {
        if (next) m->flat = next->flat;
        m->flat.push_back(m.get());
        m->flat_mask = (next ? next->flat_mask : 0u) | m->pattern.program().channel_mask();
    }
    mods_.push_back(std::move(m));
    return mods_.back().get();
}

std::shared_ptr<const cal::DataFile> PatternSet::data_file(const std::string& name) {
    auto it = data_files_.find(name);
    if (it == data_files_.end())
        it = data_files_
                 .emplace(name, std::make_shared<const cal::DataFile>(
                                    cal::DataFile::load(files_.path(), name)))
                 .first;
    return it->second;
}

// The function and data families (stock's getfunc()): after `first` (the mixtures' two
// modifiers), the function(s), the data file(s) or picture, the function file, the data
// coordinates, then the transform.
void PatternSet::read_function(PatternModifier& m, const RawRecord& r, std::size_t first) {
    using Kind = PatternModifier::Kind;
    const std::string& t = r.type;
    const auto& s = r.sargs;
    // brightfunc: expr file; colorfunc: r g b file; brightdata: func data file x1..xn;
    // colordata: rfunc gfunc bfunc rdata gdata bdata file x1..xn; texfunc: xpert ypert zpert
    // file; texdata: xfunc yfunc zfunc xdata ydata zdata file x1..xn; colorpict: rfunc gfunc
    // bfunc picture file u v; mixfunc, mixdata, mixpict: as brightfunc, brightdata and a
    // colorpict of one function.
    const bool pict = t == "colorpict" || t == "mixpict";
    std::size_t nfuncs = 1, ndata = 0;
    if (t == "colorfunc" || t == "texfunc" || t == "colorpict") nfuncs = 3;
    if (t == "brightdata" || t == "mixdata" || pict) ndata = 1;
    if (t == "colordata" || t == "texdata") nfuncs = ndata = 3;
    m.kind = t == "brightfunc"   ? Kind::BrightFunc
             : t == "colorfunc"  ? Kind::ColorFunc
             : t == "brightdata" ? Kind::BrightData
             : t == "texfunc"    ? Kind::TexFunc
             : t == "texdata"    ? Kind::TexData
             : t == "mixfunc"    ? Kind::MixFunc
             : t == "mixdata" || t == "mixpict" ? Kind::MixData
                                                 : Kind::ColorData; // colordata, colorpict
    const bool texdata = m.kind == Kind::TexData;
    std::size_t file_at = first + nfuncs + ndata;
    if (s.size() <= file_at) throw Error(ErrorKind::User, "too few string arguments");
    std::size_t xf_at = file_at + 1;
    while (xf_at < s.size() && !is_transform_option(s[xf_at]))
        ++xf_at;
    cal::Pattern::Spec spec;
    spec.file = s[file_at];
    spec.xform.assign(s.begin() + static_cast<long>(xf_at), s.end());
    spec.real_args = r.rargs;
    spec.source = "expression";
    if (ndata == 0) {
        spec.exprs.assign(s.begin() + static_cast<long>(first),
                          s.begin() + static_cast<long>(first + nfuncs));
    } else {
        // The data coordinates, then the functions of the data values ($28 $29 $30). As in
        // stock, red's function gets all three values, green's and blue's their own unless
        // they take three arguments; texdata's and mixpict's functions all get the three.
        m.ncoords = static_cast<int>(xf_at - file_at - 1);
        spec.exprs.assign(s.begin() + static_cast<long>(file_at) + 1,
                          s.begin() + static_cast<long>(xf_at));
        if (pict) { // u then v, a picture's data being y major
            if (m.ncoords != 2)
                throw Error(ErrorKind::User, "wrong number of picture coordinates (" +
                                                 std::to_string(m.ncoords) + ", expected 2)");
            std::swap(spec.exprs[0], spec.exprs[1]);
        }
        const int c0 = cal::kStandardChannels + 1;
        auto chan = [&](int k) { return "$" + std::to_string(c0 + k); };
        const bool three = texdata || pict;
        for (std::size_t i = 0; i < nfuncs; ++i) {
            const std::string& f = s[first + i];
            bool all = (three && (nfuncs == 1 || texdata)) ||
                       (nfuncs == 3 && (i == 0 || arity(spec.file, f) >= 3));
            spec.exprs.push_back(
                f + "(" +
                (all ? chan(0) + "," + chan(1) + "," + chan(2) : chan(static_cast<int>(i))) + ")");
        }
        spec.extra_channels = {"`data 1", "`data 2", "`data 3"};
    }
    m.pattern = cal::Pattern::compile(files_, spec);
    m.to_world = cal::inverse_transform(m.pattern.to_pattern());
    m.world_identity = cal::is_identity(m.to_world);
    if (pict) {
        m.data = picture(s[first + nfuncs]);
        return;
    }
    for (std::size_t i = 0; i < ndata; ++i) {
        const std::string& name = s[first + nfuncs + i];
        auto d = data_file(name);
        if (d->dimensions() != m.ncoords)
            throw Error(ErrorKind::User, "data file \"" + name + "\" has " +
                                             std::to_string(d->dimensions()) +
                                             " dimensions, the pattern gives " +
                                             std::to_string(m.ncoords) + " coordinates");
        m.data.push_back(d);
    }
}

void PatternSet::note_warnings(const PatternModifier& m, cal::Context& ctx,
                               std::uint64_t before) const {
    if (ctx.warning_count == before) return;
    if (warnings_.fetch_add(ctx.warning_count - before) == 0) {
        std::lock_guard<std::mutex> lock(warn_mutex_);
        first_warning_ = m.loc.str() + ": " + m.type + " \"" + m.name +
                         "\": " + (ctx.warnings.empty() ? "warning" : ctx.warnings.back());
    }
    ctx.warnings.clear();
}

// Stock's raymixture() for two patterns: the chains' colours and perturbations weighed by the
// coefficient (bounded to 0..1); a side of (almost) no weight is not evaluated.
void PatternSet::mix(const PatternModifier& m, double coef, const PatternHit& hit,
                     const ObjectFrame* frame, Color& c, Vec3* pert) const {
    constexpr double kFtiny = 1e-6;
    coef = coef > 1 ? 1 : coef > 0 ? coef : 0;
    Color cf(1, 1, 1), cb(1, 1, 1);
    Vec3 pf, pb;
    if (coef > kFtiny && m.fore) apply(*m.fore, hit, frame, cf, pert ? &pf : nullptr);
    if (coef < 1 - kFtiny && m.back) apply(*m.back, hit, frame, cb, pert ? &pb : nullptr);
    for (int k = 0; k < 3; ++k)
        c[k] *= coef * cf[k] + (1 - coef) * cb[k];
    if (pert) *pert += pf * coef + pb * (1 - coef);
}

double PatternSet::evaluate(const PatternModifier& m, const PatternHit& hit,
                            const ObjectFrame* frame, Color& c, Vec3* pert) const {
    using Kind = PatternModifier::Kind;
    if (m.next) apply(*m.next, hit, frame, c, pert);
    // A texture changes only the perturbation: with no use for it, nothing to compute (stock
    // computes it and drops it, so the colour is the same).
    if (!pert && (m.kind == Kind::TexFunc || m.kind == Kind::TexData)) return -1;
    if (m.kind == Kind::Text || m.kind == Kind::MixText) {
        // Inside instances the text lies in the object's frame.
        bool on = m.text->foreground(frame ? frame->to_object.point(hit.point) : hit.point);
        if (m.kind == Kind::Text)
            c = c * (on ? m.fore_color : m.back_color);
        else if (const PatternModifier* side = on ? m.fore : m.back)
            apply(*side, hit, frame, c, pert);
        return m.kind == Kind::MixText ? (on ? 1.0 : 0.0) : -1.0;
    }
    cal::Context& ctx = thread_context();
    std::uint64_t before = ctx.warning_count;
    m.pattern.set_ray(ctx, hit, frame ? &frame->to_object : nullptr);
    double coef = -1; // a mixture's coefficient
    switch (m.kind) {
    case Kind::BrightFunc:
        c = c * m.pattern.eval(ctx, 0);
        break;
    case Kind::MixFunc:
        coef = m.pattern.eval(ctx, 0);
        break;
    case Kind::ColorFunc: {
        double v[3];
        m.pattern.eval(ctx, 0, 3, v);
        c = Color(c[0] * v[0], c[1] * v[1], c[2] * v[2]);
        break;
    }
    case Kind::TexFunc:
        add_perturbation(m, ctx, 0, frame, *pert);
        break;
    default: {
        double pt[cal::DataFile::kMaxDimensions];
        for (int i = 0; i < m.ncoords; ++i)
            pt[i] = m.pattern.eval(ctx, static_cast<std::size_t>(i));
        for (std::size_t k = 0; k < m.data.size(); ++k)
            ctx.chan[cal::kStandardChannels + 1 + k] = k > 0 && m.data[k] == m.data[0]
                                                           ? ctx.chan[cal::kStandardChannels + 1]
                                                           : m.data[k]->value(pt);
        ctx.new_evaluation();
        std::size_t f0 = static_cast<std::size_t>(m.ncoords);
        if (m.kind == Kind::BrightData)
            c = c * m.pattern.eval(ctx, f0);
        else if (m.kind == Kind::MixData)
            coef = m.pattern.eval(ctx, f0);
        else if (m.kind == Kind::TexData)
            add_perturbation(m, ctx, f0, frame, *pert);
        else
            c = Color(c[0] * m.pattern.eval(ctx, f0), c[1] * m.pattern.eval(ctx, f0 + 1),
                      c[2] * m.pattern.eval(ctx, f0 + 2));
    }
    }
    note_warnings(m, ctx, before);
    if (m.kind == Kind::MixFunc || m.kind == Kind::MixData) mix(m, coef, hit, frame, c, pert);
    return coef;
}

double PatternSet::coefficient(const PatternModifier& mix, const PatternHit& hit,
                               const ObjectFrame* frame) const {
    Color c(1, 1, 1);
    HitScope scope;
    const double coef = apply(mix, hit, frame, c, nullptr);
    return coef > 1 ? 1 : coef > 0 ? coef : 0;
}

// evaluate()'s recursion through a chain of brightfunc, colorfunc and texfunc modifiers, as a
// loop: the same evaluations in the same order, the same warnings, errors named as apply()
// names them (by each modifier from the one that failed outward).
Color PatternSet::color_flat(const PatternModifier& chain, const PatternHit& hit,
                            Vec3* pert) const {
    using Kind = PatternModifier::Kind;
    cal::Context& ctx = thread_context();
    HitScope scope(ctx);
    Color c(1, 1, 1);
    if (pert) *pert = Vec3();
    std::size_t k = 0;
    try {
        for (; k < chain.flat.size(); ++k) {
            const PatternModifier& m = *chain.flat[k];
            if (!pert && m.kind == Kind::TexFunc) continue;
            const std::uint64_t before = ctx.warning_count;
            m.pattern.set_ray(ctx, hit);
            if (m.kind == Kind::BrightFunc) {
                c = c * m.pattern.eval(ctx, 0);
            } else if (m.kind == Kind::ColorFunc) {
                double v[3];
                m.pattern.eval(ctx, 0, 3, v);
                c = Color(c[0] * v[0], c[1] * v[1], c[2] * v[2]);
            } else {
                add_perturbation(m, ctx, 0, nullptr, *pert);
            }
            if (ctx.warning_count != before) note_warnings(m, ctx, before);
        }
        return c;
    } catch (const Error& e) {
        std::string what = e.what();
        for (; k < chain.flat.size(); ++k) {
            const PatternModifier& m = *chain.flat[k];
            const std::string where = m.loc.str() + ": " + m.type + " \"" + m.name + "\": ";
            if (what.compare(0, where.size(), where) != 0) what = where + what;
        }
        throw Error(e.kind(), what);
    }
}

Color PatternSet::color(const PatternModifier* chain, const PatternHit& hit, Vec3* pert,
                        const ObjectFrame* frame) const {
    Color c(1, 1, 1);
    Vec3 p;
    if (chain) {
        if (!frame && !chain->flat.empty()) return color_flat(*chain, hit, pert);
        HitScope scope;
        apply(*chain, hit, frame, c, pert ? &p : nullptr);
    }
    if (pert) *pert = p;
    return c;
}

double PatternSet::apply(const PatternModifier& m, const PatternHit& hit, const ObjectFrame* frame,
                         Color& c, Vec3* pert) const {
    try {
        return evaluate(m, hit, frame, c, pert);
    } catch (const Error& e) { // errors met while rendering (a missing real argument...)
        std::string where = m.loc.str() + ": " + m.type + " \"" + m.name + "\": ";
        if (std::string(e.what()).compare(0, where.size(), where) == 0) throw;
        throw Error(e.kind(), where + e.what());
    }
}

namespace {

// What a pattern sees of a ray's hit: the values of the channels in `reads` (Program's channel
// mask; the others are left 0, no pattern reading them).
PatternHit pattern_hit(const Ray& r, std::uint32_t reads = ~0u) {
    auto read = [&](int channel) { return (reads >> channel & 1) != 0; };
    PatternHit h;
    h.dir = r.dir;
    h.normal = r.hit.normal;
    h.point = r.hit.point;
    if (read(cal::kRdot)) h.rdot = -dot(r.dir, r.hit.normal);
    if (read(cal::kTs)) h.shadow_dist = r.t < kHuge ? r.t : 0;
    if (read(cal::kT)) h.dist = r.primary_dist();
    if (read(cal::kLu)) h.u = r.hit.u;
    if (read(cal::kLv)) h.v = r.hit.v;
    return h;
}

} // namespace

Color pattern_color(const Scene& scene, const Material& m, const Ray& r, Vec3* pert) {
    if (pert) *pert = Vec3();
    // A material inside instances: its patterns are the object's, in the object's frame.
    const InstanceFrame* f = r.hit.frame;
    const Scene& owner = f ? *f->scene : scene;
    if (!m.pattern || !owner.patterns) return Color(1, 1, 1);
    if (!f && !m.pattern->flat.empty())
        return owner.patterns->color_flat(*m.pattern, pattern_hit(r, m.pattern->flat_mask), pert);
    return owner.patterns->color(m.pattern, pattern_hit(r), pert, f ? &f->xf : nullptr);
}

double mixture_coefficient(const Scene& scene, const Material& m, const Ray& r) {
    const InstanceFrame* f = r.hit.frame;
    const Scene& owner = f ? *f->scene : scene;
    if (!m.mix || !owner.patterns) return 1;
    return owner.patterns->coefficient(*m.mix, pattern_hit(r), f ? &f->xf : nullptr);
}

double perturbed_normal(const Vec3& ron, double rod, const Vec3& pert, const Vec3& dir,
                        Vec3& pnorm) {
    pnorm = ron + pert;
    double len = std::sqrt(dot(pnorm, pnorm));
    if (len == 0) {
        pnorm = ron;
        return rod;
    }
    pnorm = pnorm / len;
    double newdot = -dot(pnorm, dir);
    if ((newdot > 0) != (rod > 0)) { // the perturbation would turn the surface: mirror it back
        pnorm += dir * (2 * newdot);
        newdot = -newdot;
    }
    return newdot;
}

std::string pattern_warning(const Scene& scene) {
    if (!scene.patterns || scene.patterns->warning_count() == 0) return "";
    std::uint64_t n = scene.patterns->warning_count();
    return std::to_string(n) + " pattern evaluation" + (n == 1 ? "" : "s") +
           " met a domain error (0 was used); the first: " + scene.patterns->first_warning();
}

std::string PatternSet::first_warning() const {
    std::lock_guard<std::mutex> lock(warn_mutex_);
    return first_warning_;
}

} // namespace rt
