// mat_brdf.cpp: the BRDF function materials after stock's m_brdf.c: plasfunc, metfunc,
// transfunc, plasdata, metdata, transdata (a function or data file gives the directional-diffuse
// part toward light sources; interreflection is diffuse) and BRTDfunc (reflection and
// transmission colour expressions for mirror and straight-through rays, front and back diffuse
// reflection, diffuse transmission, and a directional function toward sources).
#include "rtrace_core/mat_func.h"
#include "rtrace_core/render.h"

#include <cmath>

namespace rt {
namespace {

bool is_type(MatType t, MatType a, MatType b) {
    return t == a || t == b;
}

// Stock's BRDFDAT and dirbrdf(): the coefficient toward a source.
struct BrdfData : Renderer::DirectFn {
    const Ray* rp = nullptr;
    const Material* mp = nullptr;
    const MatFunc* f = nullptr;
    const FuncHit* h = nullptr;
    Color mcolor, rdiff, tdiff;
    double rspec = 0, trans = 0, tspec = 0;

    // The directional part's value(s) for light from ldir; false on a domain error (stock's
    // "compute error": the diffuse part only).
    bool directional(const Vec3& ldir, double omega, Color& c) const {
        cal::Context& ctx = material_context();
        const std::uint64_t before = ctx.warning_count;
        f->bind(ctx, *rp, h->ron, h->rod, h->pnorm, h->pdot, mcolor);
        const Vec3 l = f->to_function(ldir);
        double args[MatFunc::kMaxCallArgs] = {l.x, l.y, l.z, omega, 0};
        f->set_args(ctx, args, 4);
        if (mp->type == MatType::BrtdFunc) {
            for (int i = 0; i < 3; ++i)
                c[i] = f->brtd[i] >= 0        ? f->eval(ctx, f->brtd[i])
                       : f->brtd_same[i] >= 0 ? c[f->brtd_same[i]]
                                              : 0.0;
        } else if (!f->data) {
            c = Color(f->eval(ctx, f->value));
        } else {
            double pt[cal::DataFile::kMaxDimensions];
            for (std::size_t i = 0; i < f->coords.size(); ++i)
                pt[i] = f->eval(ctx, f->coords[i]);
            double vargs[MatFunc::kMaxCallArgs] = {f->data->value(pt), l.x, l.y, l.z, omega};
            f->set_args(ctx, vargs, 5);
            c = Color(f->eval(ctx, f->value));
        }
        if (ctx.warning_count != before) {
            ctx.warnings.clear();
            f->compute_errors.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        return true;
    }

    Color coef(const Vec3& ldir, double omega) const override {
        Color cval;
        const double ldot = dot(h->pnorm, ldir);
        if (ldot <= kFtiny && ldot >= -kFtiny) return cval; // grazing
        if (ldot < 0 ? trans <= kFtiny : trans >= 1 - kFtiny) return cval;
        if (ldot > 0)
            cval += rdiff * (ldot * omega / kPi);
        else
            cval += tdiff * (-ldot * omega / kPi);
        if (ldot > 0 ? rspec <= kFtiny : tspec <= kFtiny) return cval; // diffuse only
        Color c;
        if (!directional(ldir, omega, c)) return cval;
        const MatType t = mp->type;
        if ((t == MatType::BrtdFunc ? bright(c) : c.r) <= kFtiny) return cval;
        if (ldot > 0) {
            if (is_type(t, MatType::MetFunc, MatType::MetData)) c *= mcolor;
            cval += c * (ldot * omega * rspec);
        } else {
            if (is_type(t, MatType::TransFunc, MatType::TransData)) c *= mcolor;
            cval += c * (-ldot * omega * tspec);
        }
        return cval;
    }
};

// Three colour expressions of a BRTDfunc for the ray; false on a domain error.
bool colour_exprs(const MatFunc& f, const Ray& r, const FuncHit& h, const Color& mcolor,
                  const int (&e)[3], Color& c) {
    cal::Context& ctx = material_context();
    const std::uint64_t before = ctx.warning_count;
    f.bind(ctx, r, h.ron, h.rod, h.pnorm, h.pdot, mcolor);
    for (int i = 0; i < 3; ++i)
        c[i] = f.eval(ctx, e[i]);
    if (ctx.warning_count == before) return true;
    ctx.warnings.clear();
    f.compute_errors.fetch_add(1, std::memory_order_relaxed);
    return false;
}

} // namespace

// Stock's m_brdf2(): plasfunc, metfunc, transfunc and their data forms.
void Renderer::shade_brdf(Ray& r, const Material& m) const {
    if (r.crtype & kShadow) return; // opaque to shadow rays, as stock
    const FuncHit h = function_hit(scene_, m, r, true);
    BrdfData nd;
    nd.rp = &r;
    nd.mp = &m;
    nd.f = m.func.get();
    nd.h = &h;
    nd.mcolor = m.color * h.pcol;
    nd.rspec = m.spec;
    if (is_type(m.type, MatType::TransFunc, MatType::TransData)) {
        nd.trans = m.trans * (1 - nd.rspec);
        nd.tspec = nd.trans * m.tspec;
        nd.tdiff = nd.mcolor * (nd.trans - nd.tspec);
    }
    nd.rdiff = nd.mcolor * (1 - nd.trans - nd.rspec);
    r.col = Color();
    if (nd.trans < 1 - kFtiny)
        r.col += ambient_->multambient(r, h.pnorm, nd.mcolor * (1 - nd.trans));
    if (nd.trans > kFtiny) r.col += ambient_->multambient(r, -h.pnorm, nd.mcolor * nd.trans);
    direct(r, nd);
}

// Stock's m_brdf(): BRTDfunc.
void Renderer::shade_brtdf(Ray& r, const Material& m) const {
    const MatFunc& f = *m.func;
    const auto& a = m.rargs;
    FuncHit h = function_hit(scene_, m, r, false);
    const double rod = h.rod;
    if (rod < 0) { // orient the perturbed values toward the ray; the ray's own stay as they are
        h.pdot = -h.pdot;
        h.pnorm = -h.pnorm;
        h.pert = -h.pert;
    }
    BrdfData nd;
    nd.rp = &r;
    nd.mp = &m;
    nd.f = &f;
    nd.h = &h;
    nd.rspec = nd.tspec = 1;
    nd.trans = 0.5;
    nd.mcolor = h.pcol;
    nd.rdiff = (rod > 0 ? Color(a[0], a[1], a[2]) : Color(a[3], a[4], a[5])) * nd.mcolor;
    nd.tdiff = Color(a[6], a[7], a[8]) * nd.mcolor;
    const bool hasrefl = intens(nd.rdiff) > kFtiny, hastrans = intens(nd.tdiff) > kFtiny;
    r.col = Color();
    Color c;
    if (colour_exprs(f, r, h, nd.mcolor, f.trans, c)) { // the straight-through ray
        Ray tr;
        if (spawn(tr, r, kTransmitted, c)) {
            tr.dir = r.dir;
            if (h.tex && !(r.crtype & (kShadow | kAmbientRay))) {
                Vec3 d = r.dir - h.pert;
                if (normalize(d) > 0) tr.dir = d;
            }
            trace(tr);
            r.col += tr.col * c;
        }
    }
    if (r.crtype & kShadow) return; // the rest is shadow
    if (colour_exprs(f, r, h, nd.mcolor, f.refl, c)) { // the mirror ray
        Ray lr;
        if (spawn(lr, r, kReflected, c)) {
            lr.dir = normalized(r.dir + h.pnorm * (2 * h.pdot));
            trace(lr);
            r.col += lr.col * c;
        }
    }
    if (hasrefl) r.col += ambient_->multambient(r, h.pnorm, nd.rdiff);
    if (hastrans) r.col += ambient_->multambient(r, -h.pnorm, nd.tdiff);
    if (hasrefl || hastrans || m.sargs[6] != "0") direct(r, nd);
}

} // namespace rt
