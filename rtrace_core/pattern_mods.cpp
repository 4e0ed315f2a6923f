// pattern_mods.cpp: reading pattern and texture records as stock's getfunc() does (expressions,
// file, transform in the string arguments; the real arguments are arg(1)..) and evaluating chains.
#include "rtrace_core/pattern_mods.h"

#include "rtrace_core/cal/cal_program.h"
#include "rtrace_core/error.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"

#include <cmath>

namespace rt {

namespace {

// A string argument starting a transform option ends the expressions and files.
bool is_xform_option(const std::string& s) {
    static const char* const kOpts[] = {"-t", "-s", "-rx", "-ry", "-rz", "-mx", "-my", "-mz", "-i"};
    for (const char* o : kOpts)
        if (s == o) return true;
    return false;
}

// Per-thread evaluation state: a Context belongs to one thread and is rebound as patterns
// change, so no lock is taken while rendering.
cal::Context& thread_context() {
    thread_local cal::Context ctx;
    return ctx;
}

// A texture's displacement (entries first..first+2, pattern space) added to pert in world space
// (through the object's frame inside instances), divided by the transforms' scale as stock does.
void add_perturbation(const PatternModifier& m, cal::Context& ctx, std::size_t first,
                      const ObjectFrame* frame, Vec3& pert) {
    Vec3 d(m.pattern.eval(ctx, first), m.pattern.eval(ctx, first + 1),
           m.pattern.eval(ctx, first + 2));
    d = m.to_world.vector(d) / std::fabs(m.to_world.sca);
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
    return t == "brightfunc" || t == "colorfunc" || t == "brightdata" || t == "colordata" ||
           t == "texfunc" || t == "texdata";
}

const PatternModifier* PatternSet::add(const RawRecord& r, const PatternModifier* next) {
    auto m = std::make_unique<PatternModifier>();
    m->type = r.type;
    m->name = r.id;
    m->loc = r.loc;
    m->next = next;
    std::string where = r.loc.str() + ": " + r.type + " \"" + r.id + "\": ";
    const auto& s = r.sargs;
    if (!r.iargs.empty()) throw Error(ErrorKind::User, where + "takes no integer arguments");
    // brightfunc: expr file; colorfunc: r g b file; brightdata: func data file x1..xn;
    // colordata: rfunc gfunc bfunc rdata gdata bdata file x1..xn; texfunc: xpert ypert zpert
    // file; texdata: xfunc yfunc zfunc xdata ydata zdata file x1..xn. Then the transform.
    std::size_t nfuncs = 1, ndata = 0;
    if (r.type == "colorfunc" || r.type == "texfunc") nfuncs = 3;
    if (r.type == "brightdata") ndata = 1;
    if (r.type == "colordata" || r.type == "texdata") nfuncs = ndata = 3;
    m->kind = r.type == "brightfunc"   ? PatternModifier::Kind::BrightFunc
              : r.type == "colorfunc"  ? PatternModifier::Kind::ColorFunc
              : r.type == "brightdata" ? PatternModifier::Kind::BrightData
              : r.type == "colordata"  ? PatternModifier::Kind::ColorData
              : r.type == "texfunc"    ? PatternModifier::Kind::TexFunc
                                       : PatternModifier::Kind::TexData;
    const bool texdata = m->kind == PatternModifier::Kind::TexData;
    m->texture = texdata || m->kind == PatternModifier::Kind::TexFunc || (next && next->texture);
    std::size_t file_at = nfuncs + ndata;
    if (s.size() <= file_at) throw Error(ErrorKind::User, where + "too few string arguments");
    std::size_t xf_at = file_at + 1;
    while (xf_at < s.size() && !is_xform_option(s[xf_at]))
        ++xf_at;
    cal::Pattern::Spec spec;
    spec.file = s[file_at];
    spec.xform.assign(s.begin() + static_cast<long>(xf_at), s.end());
    spec.real_args = r.rargs;
    spec.source = "expression";
    if (ndata == 0) {
        spec.exprs.assign(s.begin(), s.begin() + static_cast<long>(nfuncs));
    } else {
        // The data coordinates, then the functions of the data values ($28 $29 $30). As in
        // stock, red's function gets all three values, green's and blue's their own unless
        // they take three arguments; texdata's functions all get the three.
        m->ncoords = static_cast<int>(xf_at - file_at - 1);
        spec.exprs.assign(s.begin() + static_cast<long>(file_at) + 1,
                          s.begin() + static_cast<long>(xf_at));
        const int c0 = cal::kStandardChannels + 1;
        auto chan = [&](int k) { return "$" + std::to_string(c0 + k); };
        for (std::size_t i = 0; i < nfuncs; ++i) {
            bool all = texdata || (nfuncs == 3 && (i == 0 || arity(spec.file, s[i]) >= 3));
            spec.exprs.push_back(
                s[i] + "(" +
                (all ? chan(0) + "," + chan(1) + "," + chan(2) : chan(static_cast<int>(i))) + ")");
        }
        spec.extra_channels = {"`data 1", "`data 2", "`data 3"};
    }
    try {
        m->pattern = cal::Pattern::compile(files_, spec);
        m->to_world = cal::inverse_transform(m->pattern.to_pattern());
        for (std::size_t i = 0; i < ndata; ++i) {
            const std::string& name = s[nfuncs + i];
            auto it = data_files_.find(name);
            if (it == data_files_.end())
                it = data_files_
                         .emplace(name, std::make_shared<const cal::DataFile>(
                                            cal::DataFile::load(files_.path(), name)))
                         .first;
            if (it->second->dimensions() != m->ncoords)
                throw Error(ErrorKind::User, "data file \"" + name + "\" has " +
                                                 std::to_string(it->second->dimensions()) +
                                                 " dimensions, the pattern gives " +
                                                 std::to_string(m->ncoords) + " coordinates");
            m->data.push_back(it->second);
        }
    } catch (const Error& e) {
        throw Error(e.kind(), where + e.what());
    }
    mods_.push_back(std::move(m));
    return mods_.back().get();
}

void PatternSet::evaluate(const PatternModifier& m, const PatternHit& hit, const ObjectFrame* frame,
                          Color& c, Vec3& pert) const {
    if (m.next) apply(*m.next, hit, frame, c, pert);
    cal::Context& ctx = thread_context();
    std::uint64_t before = ctx.warning_count;
    m.pattern.set_ray(ctx, hit, frame ? &frame->to_object : nullptr);
    switch (m.kind) {
    case PatternModifier::Kind::BrightFunc:
        c = c * m.pattern.eval(ctx, 0);
        break;
    case PatternModifier::Kind::ColorFunc:
        c = Color(c[0] * m.pattern.eval(ctx, 0), c[1] * m.pattern.eval(ctx, 1),
                  c[2] * m.pattern.eval(ctx, 2));
        break;
    case PatternModifier::Kind::TexFunc:
        add_perturbation(m, ctx, 0, frame, pert);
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
        if (m.kind == PatternModifier::Kind::BrightData)
            c = c * m.pattern.eval(ctx, f0);
        else if (m.kind == PatternModifier::Kind::TexData)
            add_perturbation(m, ctx, f0, frame, pert);
        else
            c = Color(c[0] * m.pattern.eval(ctx, f0), c[1] * m.pattern.eval(ctx, f0 + 1),
                      c[2] * m.pattern.eval(ctx, f0 + 2));
    }
    }
    if (ctx.warning_count != before) {
        if (warnings_.fetch_add(ctx.warning_count - before) == 0) {
            std::lock_guard<std::mutex> lock(warn_mutex_);
            first_warning_ = m.loc.str() + ": " + m.type + " \"" + m.name +
                             "\": " + (ctx.warnings.empty() ? "warning" : ctx.warnings.back());
        }
        ctx.warnings.clear();
    }
}

Color PatternSet::color(const PatternModifier* chain, const PatternHit& hit, Vec3* pert,
                        const ObjectFrame* frame) const {
    Color c(1, 1, 1);
    Vec3 p;
    if (chain) apply(*chain, hit, frame, c, p);
    if (pert) *pert = p;
    return c;
}

void PatternSet::apply(const PatternModifier& m, const PatternHit& hit, const ObjectFrame* frame,
                       Color& c, Vec3& pert) const {
    try {
        evaluate(m, hit, frame, c, pert);
    } catch (const Error& e) { // errors met while rendering (a missing real argument...)
        std::string where = m.loc.str() + ": " + m.type + " \"" + m.name + "\": ";
        if (std::string(e.what()).compare(0, where.size(), where) == 0) throw;
        throw Error(e.kind(), where + e.what());
    }
}

Color pattern_color(const Scene& scene, const Material& m, const Ray& r, Vec3* pert) {
    if (pert) *pert = Vec3();
    // A material inside instances: its patterns are the object's, in the object's frame.
    const InstanceFrame* f = r.hit.frame;
    const Scene& owner = f ? *f->scene : scene;
    if (!m.pattern || !owner.patterns) return Color(1, 1, 1);
    PatternHit h;
    h.dir = r.dir;
    h.normal = r.hit.normal;
    h.point = r.hit.point;
    h.rdot = -dot(r.dir, r.hit.normal);
    h.shadow_dist = r.t < kHuge ? r.t : 0;
    h.dist = r.primary_dist();
    h.u = r.hit.u;
    h.v = r.hit.v;
    return owner.patterns->color(m.pattern, h, pert, f ? &f->xf : nullptr);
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
