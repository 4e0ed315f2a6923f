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
    const Color mcolor = m.color * pattern_color(scene_, m, r);
    Ray nr;
    if (!spawn(nr, r, kReflected, mcolor)) return;
    nr.dir = normalized(reflect_about(r.dir, r.hit.normal, rod));
    if (aimed) nr.src = sources_[r.src].parent;
    trace(nr);
    r.col = nr.col * mcolor;
}

} // namespace rt
