// mat_light.cpp: the emitting materials light, illum, glow and spotlight, after Radiance's
// m_light() (source.c): what a ray sees where it hits an emitter.
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"

#include <cmath>

namespace rt {

void Renderer::shade_light(Ray& r, const Material& m) const {
    const int surf = r.hit.surf;
    const double rod = -dot(r.dir, r.hit.normal);
    auto distglow = [&](double d) {
        return m.type == MatType::Glow && m.maxrad >= -kFtiny && d > m.maxrad;
    };
    r.col = Color();
    // Ambient and rough-specular rays do not count sources the direct calculation counts.
    if ((r.crtype & (kAmbientRay | kSpecular)) &&
        !((r.crtype & kShadow) || rod < 0 || distglow(r.t)))
        return;
    // A shadow ray aimed at another source is blocked here.
    if (r.src >= 0 && sources_[r.src].surf != surf && m.type != MatType::Illum) return;
    // An illum is invisible (or its alternate material) except to rays aimed at it.
    if (m.type == MatType::Illum && (r.src < 0 || sources_[r.src].surf != surf ||
                                     (sources_[r.src].flags & LightSource::kVirtual))) {
        shade_alternate(r, m);
        return;
    }
    if (!(opt_.dv || (r.crtype & kShadow) || distglow(r.primary_dist()))) return;
    if (rod < 0) return; // the back of an emitter is black
    if (m.type == MatType::Spotlight) {
        Vec3 aim = normalized(m.spot_dir);
        if (dot(-r.dir, aim) < std::cos(m.spot_angle * kPi / 360.0)) return;
    }
    r.col = m.color * pattern_color(scene_, m, r); // patterns: a sky's distribution etc.
}

} // namespace rt
