// mat_dielectric.cpp: dielectric and interface after Radiance's dielectric.c: Fresnel refraction
// and reflection, with the extinction of the medium a ray travels.
#include "rtrace_core/mat_common.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"

#include <cmath>

namespace rt {

void Renderer::shade_dielectric(Ray& r, const Material& m) const {
    const Vec3 ron = r.hit.normal;
    const double rod = -dot(r.dir, ron);
    Vec3 dnorm = ron, pert;
    // Patterns scale the media's transmission; a texture perturbs the normal, and so which side
    // the ray meets (stock's dielectric.c), except where a ray would go to the wrong side.
    const Color pcol = pattern_color(scene_, m, r, &pert);
    double tex = dot(pert, pert) > kFtiny * kFtiny ? 1 : 0;
    double cos1 = tex ? perturbed_normal(ron, rod, pert, r.dir, dnorm) : rod;
    const bool iface = m.type == MatType::Interface;
    double nratio =
        iface ? m.rindex / m.rindex2 : m.rindex + m.hartmann / 550.0; // MLAMBDA = 550 nm
    // Extinction coefficients of a medium from its transmission per unit length.
    auto extinction = [](const Color& c) {
        auto mylog = [](double x) { return x <= 1e-12 ? 27.6 : -std::log(x); };
        return Color(mylog(c.r), mylog(c.g), mylog(c.b));
    };
    Color ctrans, rext = r.ext;
    if (cos1 < 0) { // inside, leaving
        tex = -tex;
        cos1 = -cos1;
        dnorm = -dnorm;
        // The reflected ray stays inside: its medium is this one.
        rext = extinction(m.color * pcol);
        // As stock, the medium the ray crossed takes the pattern where the ray leaves it.
        if (m.pattern) r.ext = rext;
        if (iface)
            ctrans = extinction(m.color2 * pcol);
        else
            ctrans = Color(); // back to the (clear) outside medium
    } else {                  // outside, entering
        nratio = 1.0 / nratio;
        ctrans = extinction(m.color * pcol);
        // An interface names the medium outside it: the ray that arrived crossed that one (stock
        // sets the arriving ray's extinction), and the reflected ray stays in it.
        if (iface) r.ext = rext = extinction(m.color2 * pcol);
    }
    r.col = Color();
    double d1 = cos1 * cos1;
    double d2 = 1 - nratio * nratio * (1 - d1);
    double refl = 1;
    if (d2 > kFtiny) {
        double cos2 = std::sqrt(d2);
        double r1e = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
        r1e *= r1e;
        double r1m = (1 / cos1 - nratio / cos2) / (1 / cos1 + nratio / cos2);
        r1m *= r1m;
        refl = 0.5 * (r1e + r1m);
        double tr = (1 - refl) * nratio * nratio;
        Ray p;
        if (spawn(p, r, kRefracted, Color(tr))) {
            double k = nratio * cos1 - cos2;
            p.dir = normalized(r.dir * nratio + dnorm * k);
            if (tex != 0 && dot(p.dir, ron) * tex >= -kFtiny) // would not cross: no texture
                p.dir = normalized(r.dir * nratio + ron * (k * tex));
            p.ext = ctrans;
            trace(p);
            r.col += p.col * tr;
        }
    }
    if (r.crtype & kShadow) return;
    Ray q;
    if (spawn(q, r, kReflected, Color(refl))) {
        q.dir = normalized(reflect_about(r.dir, dnorm, cos1));
        if (tex != 0 && dot(q.dir, ron) * tex <= kFtiny) // would go in: no texture
            q.dir = normalized(reflect_about(r.dir, ron, rod));
        q.ext = rext;
        trace(q);
        r.col += q.col * refl;
    }
}

} // namespace rt
