// lights.h: the scene's light sources as the rasteriser sees them: area sources as point-like
// pieces (shadowed by one cube map per source), distant sources as directions (one shadow map
// each).
#pragma once
#include "rtrace_core/scene.h"

#include <string>
#include <vector>

namespace rt {
namespace snap {

// One part of a source. Its solid angle seen from a point x at distance d along unit direction l
// (from x toward the piece) is, as in Radiance's direct calculation:
//   Flat:     area * cos(normal, -l) / d^2, zero behind the emitting side; a piece of a polygon
//             source (nverts > 0) gives its diffuse light exactly instead, by Lambert's formula
//   Sphere:   2 pi (1 - sqrt(1 - r^2 / d^2)), the exact solid angle of a ball
//   Cylinder: 2 r len sin(axis, l) / d^2, the projected area of the piece
//   Distant:  omega, in a fixed direction
struct LightPiece {
    enum Kind { Flat = 0, Sphere = 1, Cylinder = 2, Distant = 3 };
    Kind kind = Flat;
    Vec3 pos;          // Distant: unit direction toward the source
    Vec3 axis;         // Flat: emitting normal; Cylinder: unit axis
    double size = 0;   // Flat: area; Sphere, Cylinder: radius; Distant: solid angle
    double length = 0; // Cylinder
    int light = 0;     // index into LightSet::lights
    int nverts = 0;    // Flat pieces of polygons: a convex triangle or quad, counter-clockwise
    Vec3 poly[4];      // about axis
};

struct Light {
    int surface = 0; // Scene::surfaces index
    bool distant = false;
    Color radiance;
    Vec3 centre;           // point lights: where the cube shadow map is taken
    Vec3 dir;              // distant lights: unit direction toward the source
    double half_angle = 0; // distant: radians
    double maxrad = 0;     // glow: lights only points closer than this (0 = everywhere)
    bool spot = false;     // spotlight: lights only inside its cone
    Vec3 spot_aim;         // unit
    double spot_cos = -1, spot_flen = 0;
    int first_piece = 0, pieces = 0;
};

// A source surface at infinity that a view ray can see (sun disc, sky glow).
struct BackgroundSource {
    int surface = 0;
    Vec3 dir;
    double cos_half = 1, half_angle = 0;
    Color radiance;
};

struct LightOptions {
    double piece_size = 0; // largest extent of a non-polygon piece; 0 = a quarter of the scene
    int max_pieces_per_light = 64;
    double distant_piece_deg = 10; // distant sources wider than this are split into directions
    // Surfaces from this index on were placed by instances (placed.h): they light nothing.
    size_t lit_surfaces = static_cast<size_t>(-1);
};

struct LightSet {
    std::vector<Light> lights;
    std::vector<LightPiece> pieces;
    std::vector<BackgroundSource> background;
    std::vector<std::string> notes; // one line per source, for -t reports
};

// Which surfaces are sources follows Radiance: light, illum and spotlight always; glow only with
// maxrad > 0 and not at infinity (a distant glow lights nothing directly).
LightSet collect_lights(const Scene& scene, const LightOptions& opt);

// Whether a view ray sees the surface at all: an illum with no alternate material (or "void") is
// invisible to everything but the shadow rays aimed at it. visible_material: a surface drawn with
// m.
bool visible_to_view(const Surface& s);
bool visible_material(const Material& m);

// The material the preview shades a surface drawn with `m` by: an illum's or mirror's alternate,
// a mixture's first material.
inline const Material& shading_material(const Material* m) {
    if ((m->type == MatType::Illum || m->type == MatType::Mirror) && m->has_alt && m->alt)
        m = m->alt;
    // A mixture of materials: the preview shows its first (or only) material.
    while (m->type == MatType::Mixture && (m->mix_fore || m->mix_back))
        m = m->mix_fore ? m->mix_fore : m->mix_back;
    return *m;
}
inline const Material& shading_material(const Surface& s) {
    return shading_material(s.mat);
}

inline bool pure_specular(const Material& m) {
    switch (m.type) {
    case MatType::Mirror:
        return true;
    case MatType::Plastic:
    case MatType::Metal:
    case MatType::Trans:
        return m.spec > kFtiny && m.rough * m.rough <= kFtiny;
    default:
        return false;
    }
}

} // namespace snap
} // namespace rt
