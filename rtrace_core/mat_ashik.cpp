// mat_ashik.cpp: ashik2 after stock's ashikhmin.c: the Ashikhmin-Shirley anisotropic Phong model
// (Ashikhmin and Shirley, "An anisotropic Phong BRDF model", JGT 2000) with Schlick's Fresnel
// approximation, oriented by the u vector of the function file.
#include "rtrace_core/mat_aniso.h"
#include "rtrace_core/mat_func.h"

#include <algorithm>
#include <cmath>

namespace rt {
namespace {

double schlick_fresnel(double c) {
    const double p = 1 - c;
    return p * p * p * p * p;
}

struct AshikData : Renderer::DirectFn {
    const Ray* rp = nullptr;
    Color mcolor, scolor;
    Vec3 n, u, v;
    double nu = 0, nv = 0, pdot = 0;
    bool refl = false;

    Color coef(const Vec3& ldir, double omega) const override {
        Color cval;
        const double ldot = dot(n, ldir);
        if (ldot <= kFtiny) return cval;
        cval += mcolor * (ldot * omega / kPi * (1 - schlick_fresnel(ldot)));
        if (!refl) return cval;
        const Vec3 h = normalized(ldir - rp->dir);
        double d1 = dot(u, h), d2 = dot(v, h);
        d1 *= d1 * nu;
        d2 *= d2 * nv;
        const double nh = dot(n, h);
        double s = std::pow(nh, (d1 + d2) / (1 - nh * nh));
        s *= std::sqrt((nu + 1) * (nv + 1));
        s /= 8 * kPi * dot(ldir, h) * std::max(ldot, pdot);
        if (s > kFtiny) cval += scolor * (s * ldot * omega);
        return cval;
    }
};

// ashiksamp(): half vectors drawn from the model's distribution, one ray each (-ss rays).
void ashik_sample(const Renderer& ren, Ray& r, const AshikData& nd, const Vec3& ron) {
    const RenderOptions& opt = ren.options();
    const unsigned type = kReflected | kSpecular;
    Ray sr;
    if (!ren.spawn(sr, r, type, nd.scolor)) return;
    const int nstarget = specular_samples(opt, r, sr);
    const Color coef = sr.coef;
    const double w = sr.weight;
    int taken = 0;
    for (int trials = 0, maxiter = 10 * nstarget; taken < nstarget && trials < maxiter; ++trials) {
        const double phi = 2 * kPi * r.rng->next(), rv1 = r.rng->next();
        double cosph = std::sqrt(nd.nv + 1) * std::cos(phi);
        double sinph = std::sqrt(nd.nu + 1) * std::sin(phi);
        const double len = 1 / std::sqrt(cosph * cosph + sinph * sinph);
        cosph *= len;
        sinph *= len;
        const double costh =
            std::pow(rv1, 1 / (nd.nu * cosph * cosph + nd.nv * sinph * sinph + 1));
        if (costh <= kFtiny) continue;
        const double sinth = std::sqrt(1 - costh * costh);
        const Vec3 h = nd.u * (cosph * sinth) + nd.v * (sinph * sinth) + nd.n * costh;
        Ray sx;
        if (!ren.spawn(sx, r, type, coef)) break;
        sx.weight = w;
        sx.dir = r.dir + h * (-2 * dot(h, r.dir));
        if (dot(sx.dir, ron) <= kFtiny) continue;
        normalize(sx.dir);
        ren.trace(sx);
        r.col += sx.col * coef;
        ++taken;
    }
}

} // namespace

void Renderer::shade_ashik(Ray& r, const Material& m) const {
    if (r.crtype & kShadow) return; // opaque to shadow rays, as stock
    const FuncHit h = function_hit(scene_, m, r, true);
    const MatFunc& f = *m.func;
    const auto& a = m.rargs;
    AshikData nd;
    nd.rp = &r;
    nd.mcolor = Color(a[0], a[1], a[2]) * h.pcol;
    nd.scolor = Color(a[3], a[4], a[5]);
    nd.nu = a[6];
    nd.nv = a[7];
    nd.pdot = std::max(h.pdot, 0.001);
    nd.n = h.pnorm;
    bool rblt = false;
    if (intens(nd.scolor) > kFtiny) {
        nd.refl = true;
        rblt = opt_.st >= bright(nd.scolor) - kFtiny;
        const double fres = schlick_fresnel(nd.pdot);
        for (int i = 0; i < 3; ++i)
            nd.scolor[i] += (1 - nd.scolor[i]) * fres;
    }
    cal::Context& ctx = material_context();
    f.bind(ctx, r, h.ron, h.rod, h.pnorm, h.pdot, nd.mcolor);
    const Vec3 u = f.orientation(ctx);
    Vec3 v = cross(nd.n, u);
    if (normalize(v) == 0) { // u along the normal: some perpendicular, the powers' harmonic mean
        if (std::fabs(nd.nu - nd.nv) > 0.1) f.bad_orientations.fetch_add(1, std::memory_order_relaxed);
        nd.u = perpendicular(nd.n);
        nd.v = cross(nd.n, nd.u);
        nd.nu = nd.nv = 2 / (1 / (nd.nu + 1e-5) + 1 / (nd.nv + 1e-5));
    } else {
        nd.v = v;
        nd.u = cross(v, nd.n);
    }
    r.col = Color();
    if (nd.refl && !rblt) ashik_sample(*this, r, nd, h.ron);
    if (intens(nd.mcolor) > kFtiny) {
        Color c = nd.mcolor;
        if (rblt) c += nd.scolor;
        r.col += ambient_->multambient(r, nd.n, c);
    }
    direct(r, nd);
}

} // namespace rt
