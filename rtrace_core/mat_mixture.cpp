// mat_mixture.cpp: mixtures of two materials (mixfunc, mixdata, mixpict, mixtext naming
// materials), after Radiance's raymixture(): the ray is shaded by each material with its share of
// the weight, and the two values are summed by the coefficient; a void side lets the ray through.
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/render.h"

namespace rt {

void Renderer::shade_mixture(Ray& r, const Material& m) const {
    const double coef = mixture_coefficient(scene_, m, r);
    // One side: the ray as this material shades it, its weight and coefficient scaled by the
    // side's share (so that its children are pruned as stock prunes them).
    auto side = [&](const Material* mat, double share) {
        Ray s = r;
        s.weight *= share;
        s.coef *= share;
        s.col = Color();
        if (mat)
            shade_with(s, *mat);
        else
            pass_through(s);
        return s.col * share;
    };
    Color c;
    if (coef > kFtiny) c += side(m.mix_fore, coef);
    if (coef < 1 - kFtiny) c += side(m.mix_back, 1 - coef);
    r.col = c;
}

} // namespace rt
