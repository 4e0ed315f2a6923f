// mat_antimatter.cpp: antimatter after Radiance's m_clip.c: the set of modifiers a ray passes
// through, grown and shrunk where it crosses antimatter surfaces.
#include "rtrace_core/render.h"

#include <algorithm>

namespace rt {

void Renderer::shade_antimatter(Ray& r, const Material& m) const {
    // Entering (the ray meets the front) adds what the antimatter names to the set the ray passes
    // through, leaving takes it away again.
    ClipSet next;
    if (r.clip) next = *r.clip;
    const bool entering = -dot(r.dir, r.hit.normal) > 0;
    for (const Material* c : m.clips) {
        auto it = std::find(next.mods.begin(), next.mods.end(), c);
        if (entering && it == next.mods.end())
            next.mods.push_back(c);
        else if (!entering && it != next.mods.end())
            next.mods.erase(it);
    }
    r.newclip = &next;
    if (m.clip_face) {
        // Inside an object it cuts (counted over the ray's straight-through ancestors), the cut
        // shows the first modifier, facing the ray.
        int inside = 0;
        for (const Ray* rp = &r; rp->parent; rp = rp->parent) {
            const Ray& p = *rp->parent;
            if ((rp->rtype & (kShadow | kReflected | kAmbientRay | kSpecular)) || p.hit.surf < 0)
                continue;
            const Material* pm = hit_material(scene_, p.hit);
            if (std::find(m.clips.begin(), m.clips.end(), pm) == m.clips.end()) continue;
            inside += -dot(p.dir, p.hit.normal) > 0 ? 1 : -1;
        }
        if (inside > 0) {
            r.hit.normal = -r.hit.normal;
            shade_with(r, *m.clip_face);
            r.newclip = r.clip;
            return;
        }
    }
    pass_through(r);
    r.newclip = r.clip; // `next` ends here
}

} // namespace rt
