// raster.h: the OpenGL preview renderer: shadow maps, the shaded G-buffer pass, planar mirrors
// and cube environment maps (the paper's Snapshot, section 4.1), on a context made by GlContext.
#pragma once
#include "rtrace_core/scene.h"
#include "rtrace_core/view.h"
#include "snapshot/lights.h"
#include "snapshot/tessellate.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rt {
namespace snap {

struct Placements; // placed.h

struct RasterOptions {
    Color ambient;           // -av: constant ambient radiance, as rpict at -ab 0
    int shadow_res = 512;    // -M: cube face / distant map size
    bool shadows = true;     // -dv-: no shadow maps
    bool reflections = true; // -Rf-: no planar mirrors, no environment maps
    int env_res = 128;       // cube environment map face size
    int max_mirrors = 16;    // planar reflectors beyond this get the ambient only
    int max_env_maps = 16;
    double tolerance_px = 0.15; // -T: largest mesh deviation on screen
};

// One rendered view: row 0 is the top (as Radiance pictures store it), width * height pixels.
struct Frame {
    int width = 0, height = 0;
    std::vector<float> color;  // rgb radiance
    std::vector<float> normal; // xyz, world space, unit, facing the viewer (0 where nothing)
    std::vector<float> depth;  // distance along the ray from its origin; kHuge where nothing
    std::vector<float> albedo; // rgb reflectance of the material (0 for emitters and nothing)
    std::vector<uint32_t> id;  // surface index + 1; 0 = nothing
};

struct RasterStats {
    size_t triangles = 0;           // drawn, instanced ones once per placement
    size_t instanced_triangles = 0; // of them: drawn by instanced draws
    int placements = 0, placed_files = 0;
    int point_lights = 0, distant_lights = 0, shadow_maps = 0, mirrors = 0, env_maps = 0;
    int cube_faces = 0; // fisheye views: faces rendered
};

class Rasterizer {
  public:
    // Tessellates the scene for `view` at xres x yres (density follows that view), uploads it and
    // builds the shaders. The GL context must be current. `placed`: the flat surfaces of
    // instances and meshes (place_instances, made with opt.reflections), each file uploaded
    // once and drawn once per placement with its transform; it must outlive the renderer.
    Rasterizer(const Scene& scene, const LightSet& lights, const View& view, int xres, int yres,
               const RasterOptions& opt, const Placements* placed = nullptr);
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Cube shadow maps for point lights, ordinary shadow maps for distant ones.
    void render_shadow_maps();
    // Cube environment maps for curved mirror-like surfaces (needs the shadow maps first).
    void render_environment_maps();
    // The view given to the constructor, at its resolution: perspective and parallel views
    // directly, the other types through six cube faces looked up per pixel with View::ray.
    Frame render();

    const RasterStats& stats() const { return stats_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    RasterStats stats_;
};

// Whether the preview draws the surface in its transparent pass (glass, dielectric, interface,
// and trans with a specular transmission that shows what lies behind).
bool is_transparent(const Surface& s);
bool is_transparent(const Material* m); // a surface drawn with m

} // namespace snap
} // namespace rt
