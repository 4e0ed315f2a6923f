// trace_guide.h: the guide traced by the core itself (qsrpict -Eg S), instead of a rasterised
// preview: one primary ray at every S-th pixel of each S-th row, shaded with direct light only
// (no ambient calculation), recording what it hit (surface, material, normal, distance) and its
// -ab 0 radiance; a grid cell whose corners disagree is an edge, at the picture's resolution.
#pragma once
#include "rtrace_core/render.h"
#include "rtrace_core/view.h"
#include "selective/guide.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace qsr {

struct TraceGuideOptions {
    int step = 4;            // -Eg: pixels between grid points (1 = every pixel)
    double crease_deg = 30;  // one surface turned by more than this between corners: an edge
    double depth_tol = 0.05; // a corner off the other's tangent plane by this share of its distance
    double glossy_spec = 0.25; // plastic, metal, trans with this much specularity: traced (an edge)
    double min_step = 0.02;    // breaks in the light below this (rounding) read as 0
    int threads = 1;
    uint64_t seed = 0; // the frame's (0: rpict's -u-); each grid point has its pixel's stream
};

// What the ray of one grid point met.
struct GuideSample {
    int surf = -1; // Hit::surf (-1: left the scene)
    int mat = -1;  // Material::index of the material shading the hit (-1: none)
    // What the hit shows: itself, or in a mirror or through glass the surface met next
    // (trace_guide_grid), whose normal the crease test compares too.
    int seen_surf = -1, seen_mat = -1;
    rt::Vec3 seen_normal;
    bool traced = false; // a material that needs tracing (needs_tracing)
    rt::Vec3 org, dir;   // the ray
    rt::Vec3 point, normal;
    double t = 0;             // distance to the hit (kHuge: none)
    float rgb[3] = {0, 0, 0}; // -ab 0 radiance (direct light, specular rays, -av)
};

// The grid: columns xs and rows (from the top) ys, every step-th pixel with the last column and
// row of the picture always included, so that every pixel lies in a cell between four corners.
struct GuideGrid {
    int width = 0, height = 0;
    std::vector<int> xs, ys;
    std::vector<GuideSample> s; // xs.size() * ys.size(), row by row (from grid row row0 on)
    size_t row0 = 0;            // the first grid row in s (a window of the grid: trace_guide_rows)
    const GuideSample& at(size_t i, size_t j) const { return s[(j - row0) * xs.size() + i]; }
    uint64_t rays = 0, primary = 0; // the rays the grid took (the renderer's counters moved so)
};

// The grid coordinates for a length and a step: 0, step, 2 step, ... and length - 1.
std::vector<int> grid_lines(int length, int step);

// Whether a surface of this material is traced wherever it shows: its look comes from specular
// rays that bend or scatter (dielectric, interface; plastic, metal and trans that are smooth and
// specular, or specular by at least glossy_spec), which no interpolation between corners keeps.
// Mirrors and glass panes are not: the guide looks into them (GuideSample::seen_surf), and their
// cells are edges where what they show changes.
bool needs_tracing(const rt::Material& m, double glossy_spec);

// Traces the grid's rays with the renderer as it is (its ambient calculation included: call
// it through trace_guide for the -ab 0 guide), and looks into mirrors and through glass. Rows of
// the grid run on o.threads threads; the result does not depend on their number.
GuideGrid trace_guide_grid(const rt::Renderer& ren, const rt::View& view, int xres, int yres,
                           const TraceGuideOptions& o);

// Whether two corners lie on one continuous surface that needs no tracing: not where they differ
// in what they hit or show (surface, material, hit or miss), in normal by more than crease_deg, or
// in depth (each off the other's tangent plane by more than depth_tol of the distance plus the bend
// their normals allow), nor where either needs tracing.
bool one_surface(const GuideSample& a, const GuideSample& b, const TraceGuideOptions& o);

// The full-resolution guide, cell by cell (a cell: four neighbouring grid points; its pixels: the
// columns and rows from its top left corner up to the next cell's, the last ones included): 1 where
// its corners are not on one surface; else how much the light along its sides breaks from the
// straight line, relative to its level (a step against the steps of the cells beside it, per
// channel; c, a tenth of the grid's mean luminance, lifts the dark end): 0.1 is a step of about
// 10%, as snapshot's -Et 0 values and rpict's -pt read; at most 1, and 0 below min_step; pixels of
// cells whose corners agree get 0.
rt::Guide guide_from_grid(const GuideGrid& g, const TraceGuideOptions& o);

// The -ab 0 guide: the renderer's ambient calculation is set aside for -av alone while the grid
// is traced, then made anew (rt::make_ambient). grid_out (may be null) gets the grid, with the
// rays it took (the renderer's own counters count them too).
rt::Guide trace_guide(rt::Renderer& ren, const rt::View& view, int xres, int yres,
                      const TraceGuideOptions& o, GuideGrid* grid_out = nullptr);

// The traced guide as a render uses it, in the memory of a few bands whatever the picture's
// height: the grid traced a band of grid rows at a time into an unlinked temporary file (112 bytes
// a grid point), the grid's mean luminance summed as it goes, then the guide's rows made from a
// window of four grid rows into another (4 bytes a pixel), read back in bands. The values are
// trace_guide's, bit for bit; the ambient calculation is set aside as there.
struct TracedGuide {
    std::unique_ptr<rt::ImageRows> rows;
    uint64_t rays = 0, primary = 0; // as GuideGrid's
};
TracedGuide trace_guide_rows(rt::Renderer& ren, const rt::View& view, int xres, int yres,
                             const TraceGuideOptions& o);

} // namespace qsr
