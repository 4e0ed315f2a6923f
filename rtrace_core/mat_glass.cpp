// mat_glass.cpp: the thin glass material after Radiance's m_glass.c: multiple reflections between
// the two faces folded into one transmitted and one reflected ray.
#include "rtrace_core/mat_common.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"

#include <algorithm>
#include <cmath>

namespace rt {

void Renderer::shade_glass(Ray& r, const Material& m) const {
    Vec3 n = r.hit.normal, pert;
    const Color pcol = pattern_color(scene_, m, r, &pert);
    double pdot = -dot(r.dir, n);
    if (pdot < 0) {
        n = -n;
        pdot = -pdot;
        pert = -pert;
    }
    // A texture perturbs the normal that reflection and the Fresnel terms use, and bends the
    // transmitted ray by (1 - n) times the perturbation, as stock's m_glass.c.
    const bool tex = dot(pert, pert) > kFtiny * kFtiny;
    if (tex) pdot = perturbed_normal(Vec3(n), pdot, pert, r.dir, n);
    const double rindex = m.rindex;
    double cos2 = std::sqrt((1 - 1 / (rindex * rindex)) + pdot * pdot / (rindex * rindex));
    Color mcolor;
    for (int i = 0; i < 3; ++i)
        mcolor[i] = std::pow(std::max(0.0, m.color[i]), 1 / cos2);
    double r1e = (pdot - rindex * cos2) / (pdot + rindex * cos2);
    r1e *= r1e;
    double r1m = (1 / pdot - rindex / cos2) / (1 / pdot + rindex / cos2);
    r1m *= r1m;
    Color trans;
    for (int i = 0; i < 3; ++i) {
        double d = mcolor[i];
        trans[i] = 0.5 * (1 - r1e) * (1 - r1e) * d / (1 - r1e * r1e * d * d) +
                   0.5 * (1 - r1m) * (1 - r1m) * d / (1 - r1m * r1m * d * d);
    }
    trans = trans * pcol; // patterns modify the transmission only
    r.col = Color();
    Ray p;
    if (spawn(p, r, kTransmitted, trans)) {
        p.dir = r.dir;
        if (tex && !(r.crtype & (kShadow | kAmbientRay))) {
            Vec3 d = r.dir + pert * (2 * (1 - rindex));
            if (normalize(d) > 0) p.dir = d;
        }
        trace(p);
        r.col = p.col * trans;
    }
    if (r.crtype & kShadow) return;
    Color refl;
    for (int i = 0; i < 3; ++i) {
        double d = mcolor[i] * mcolor[i];
        refl[i] = 0.5 * r1e * (1 + (1 - 2 * r1e) * d) / (1 - r1e * r1e * d) +
                  0.5 * r1m * (1 + (1 - 2 * r1m) * d) / (1 - r1m * r1m * d);
    }
    Ray q;
    if (spawn(q, r, kReflected, refl)) {
        q.dir = normalized(reflect_about(r.dir, n, pdot)); // n: perturbed where textured
        trace(q);
        r.col += q.col * refl;
    }
}

} // namespace rt
