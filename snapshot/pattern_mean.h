// pattern_mean.h: a patterned surface's colour in the preview: its material's colour times the
// mean of its patterns over the surface (sampled at a grid of points, seen along the normal).
#pragma once
#include "rtrace_core/scene.h"

namespace rt {
namespace snap {

// The mean colour factor of the surface's material patterns (1 1 1 without patterns, for
// mixtures and for distant sources); domain errors count as stock's (0).
Color pattern_mean(const Scene& scene, const Surface& s);

} // namespace snap
} // namespace rt
