// mat_mirror.cpp: the mirror material after Radiance's m_mirror.c; its images as virtual sources
// are made in source.cpp.
#include "rtrace_core/mat_common.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"

namespace rt {

void Renderer::shade_mirror(Ray& r, const Material& m) const {
    const int surf = r.hit.surf;
    const bool aimed = r.src >= 0 && sources_[r.src].surf == surf;
    if (m.has_alt && !aimed) {
        shade_alternate(r, m);
        return;
    }
    r.col = Color();
    if (r.src >= 0 && !aimed) return; // shadow ray for another source: blocked
    double rod = -dot(r.dir, r.hit.normal);
    if (rod < 0) return; // back is black
    Vec3 pert;
    const Color mcolor = m.color * pattern_color(scene_, m, r, &pert);
    Ray nr;
    if (!spawn(nr, r, kReflected, mcolor)) return;
    nr.dir = reflect_about(r.dir, r.hit.normal, rod);
    // Textures bend the reflection, except toward a relayed source and for ambient rays; a
    // reflection they would send into the surface stays unperturbed.
    if (!aimed && !(r.crtype & kAmbientRay) && dot(pert, pert) > kFtiny * kFtiny) {
        Vec3 pn;
        double pdot = perturbed_normal(r.hit.normal, rod, pert, r.dir, pn);
        Vec3 d = reflect_about(r.dir, pn, pdot);
        if (dot(d, r.hit.normal) > kFtiny) nr.dir = d;
    }
    nr.dir = normalized(nr.dir);
    if (aimed) nr.src = sources_[r.src].parent;
    trace(nr);
    r.col = nr.col * mcolor;
}

} // namespace rt
