// render.h: the ray tracer: rays with Radiance's types and weights, material shading, light sources
// and the direct calculation. The ambient (indirect) calculation plugs in through Ambient.
// Its parts: render.cpp (tracing), source.cpp (light sources), direct.cpp, and one file per
// material family (mat_normal, mat_mirror, mat_glass, mat_dielectric, mat_light).
#pragma once
#include "rtrace_core/counter.h"
#include "rtrace_core/geometry.h"
#include "rtrace_core/options.h"
#include "rtrace_core/rng.h"
#include "rtrace_core/scene.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rt {

// Ray types, as Radiance's crtype bits.
enum RayType : unsigned {
    kPrimary = 1,
    kShadow = 2,
    kReflected = 4,
    kRefracted = 8,
    kTransmitted = 16,
    kAmbientRay = 32,
    kSpecular = 64 // scattered by rough specular sampling
};

// The modifiers whose surfaces a ray passes through: it is inside antimatter that cuts them away.
struct ClipSet {
    std::vector<const Material*> mods;
    bool has(const Material* m) const {
        for (const Material* c : mods)
            if (c == m) return true;
        return false;
    }
};

struct Ray {
    Vec3 org, dir;
    double tmax = 0; // 0 = unlimited
    int skip = -1;   // surface the ray leaves from
    unsigned rtype = kPrimary, crtype = kPrimary;
    int level = 0;     // reflection depth
    int amb_level = 0; // ambient bounces taken so far
    int depth = 0;     // rays above this one in its tree (a hard guard against endless chains)
    double weight = 1;
    int src = -1; // light source aimed at (shadow rays)
    // A shadow ray: a surface hit before this distance lies between the point and the source
    // (0: not known). Tracing may then stop at the first opaque surface found before it.
    double block_lim = 0;
    Color coef{1, 1, 1};
    Color ext; // extinction coefficient of the medium the ray travels (dielectrics)
    const Ray* parent = nullptr;
    Rng* rng = nullptr;
    // Radiance's clipset and newcset: what this ray passes through, and what its transmitted and
    // refracted children do (reflected ones keep clip); they differ only past antimatter.
    const ClipSet* clip = nullptr;
    const ClipSet* newclip = nullptr;
    // results
    Color col;
    double t = kHuge; // distance to the hit (kHuge when none)
    Hit hit;
    double
    primary_dist() const; // distance from the primary ray's origin (Radiance's raydist(r, PRIMARY))
};

// A light source: a real emitter or a virtual one relayed by a planar mirror.
struct LightSource {
    // Flag bits. What the source is: how it is sampled and tested for hits.
    enum : unsigned { kDistant = 1, kFlat = 2, kCircle = 4, kCylinder = 128, kSphere = 256 };
    // How it behaves: a spotlight, a glow with a proximity radius, no direct source (kSkip), a
    // mirror image, a polygon other than a quadrilateral whose pieces are clipped to its outline.
    enum : unsigned { kSpot = 8, kProx = 16, kSkip = 32, kVirtual = 64, kClip = 512 };
    unsigned flags = 0;
    int surf = -1; // emitting surface (for a virtual source: the mirror)
    const Material* mat = nullptr;
    Vec3 loc;          // centroid, or unit direction for distant sources
    Vec3 normal;       // flat sources: front normal
    Vec3 su, sv;       // half-size vectors (sampling axes); distant: tangent offsets
    double ss2 = 0;    // area, or solid angle for distant sources
    double radius = 0; // sphere radius, cylinder radius
    double length = 0; // cylinder length (axis along su)
    Color radiance;
    double maxrad = 0; // proximity glow
    Vec3 aim;          // spotlight unit aim
    double spot_cos = -1, flen = 0;
    int parent = -1; // virtual: source relayed
    Vec3 mirror_n;   // virtual: mirror plane
    double mirror_d = 0;
    Color mirror_color;
    // kClip: the polygon's outline in the (su, sv) frame, u and v in [-1, 1].
    std::vector<double> poly_u, poly_v;
};

class Renderer;

// The indirect calculation (docs/ambient.md). At -ab 0 it returns coef x -av.
class Ambient {
  public:
    explicit Ambient(const Renderer& r);
    virtual ~Ambient();
    // Radiance's multambient(): indirect irradiance/pi at the ray's hit point times coef.
    virtual Color multambient(Ray& r, const Vec3& normal, const Color& coef);
    // Records made, for reports.
    virtual size_t records() const { return 0; }
    virtual std::string report() const { return ""; }
    // Writes what is still pending (the -af file) when the render ends or is interrupted.
    virtual void finish() {}
    // Warnings for the tool to print (stock rpict's ambient warnings).
    virtual std::vector<std::string> warnings() const { return {}; }

  protected:
    const Renderer& ren_;
};

// The ambient calculation for these options (ambient.cpp): the cache, or -av only at -ab 0.
std::unique_ptr<Ambient> make_ambient(const Renderer& r);

// What the renderer engaged, for -t reports ("leave out what a scene does not need").
struct RenderStats {
    Counter rays, shadow_rays, primary_rays;
    // Whether any primary ray met a surface or a distant source (set once, so threads do not
    // contend): a scene scaled or placed so that every ray misses it renders black.
    std::atomic<bool> primary_hit{false};
    // Primary rays whose value came out NaN or infinite (set to 0; the tool warns, whatever -w).
    Counter nonfinite;
};

// How many rays sample a rough specular lobe (rpict's -ss times the parent's weight, kept above
// -lw), with the child's coefficient and weight divided among them (Radiance's nstarget).
int specular_samples(const RenderOptions& opt, const Ray& parent, Ray& child);

class Renderer {
  public:
    Renderer(const Scene& scene, const RenderOptions& opt);
    ~Renderer();

    // Traces a ray (org, dir, type, weight and rng set) and fills r.col, r.t, r.hit.
    void trace(Ray& r) const;
    // A child ray from parent, Radiance's rayorigin(): false when it is not worth tracing.
    bool spawn(Ray& child, const Ray& parent, unsigned type, const Color& coef) const;
    // Primary ray for a view ray.
    Ray primary(const Vec3& org, const Vec3& dir, double tmax, Rng* rng) const;

    const Scene& scene() const { return scene_; }
    // A number no other Renderer of this process has: per-thread state keyed by it is never
    // taken for another renderer's (a later one may sit at the same address).
    uint64_t serial() const { return serial_; }
    const RenderOptions& options() const { return opt_; }
    const Bvh& bvh() const { return bvh_; }
    const std::vector<LightSource>& sources() const { return sources_; }
    RenderStats& stats() const { return stats_; }
    Ambient& ambient() const { return *ambient_; }
    void set_ambient(std::unique_ptr<Ambient> a) { ambient_ = std::move(a); }
    // Which features the scene engages, for -t reports.
    std::string engaged() const;
    // What the tool should warn of before rendering, as stock rpict does ("no light sources
    // found": nothing emits, and no glow lights the scene through the ambient calculation).
    std::vector<std::string> warnings() const;
    // What it should warn of after rendering (no primary ray met the scene). Pixels that came
    // out non-finite are counted in stats().nonfinite.
    std::vector<std::string> render_warnings() const;
    bool has_transparency() const { return has_transparency_; }

    // Direct calculation with a material's coefficient function (Radiance's direct()).
    struct DirectFn {
        virtual ~DirectFn() = default;
        // Coefficient for light arriving from unit direction ldir over solid angle omega.
        virtual Color coef(const Vec3& ldir, double omega) const = 0;
    };
    void direct(Ray& r, const DirectFn& f) const;

  private:
    const Scene& scene_;
    const uint64_t serial_;
    RenderOptions opt_;
    Bvh bvh_;
    std::vector<LightSource> sources_;
    std::vector<int> surf_source_; // surface -> first real source, or -1
    std::unique_ptr<Ambient> ambient_;
    mutable RenderStats stats_;
    bool has_transparency_ = false;
    bool has_area_sources_ = false;
    // By surface: an opaque surface that blocks every shadow ray meeting it before the ray may
    // meet anything that turns it (the boxes turn_lo_/turn_hi_); empty: no early stop.
    std::vector<uint8_t> blocks_;
    std::vector<Vec3> turn_lo_, turn_hi_;
    void make_shadow_blockers();
    // lim, or the distance at which the ray enters a box of something that turns it if nearer.
    double before_turn(const Vec3& org, const Vec3& dir, double lim) const;

    void make_sources();
    void make_virtual_sources();
    bool source_hit(Ray& r) const; // distant sources for a ray that left the scene
    void shade(Ray& r) const;
    void shade_light(Ray& r, const Material& m) const;
    void shade_normal(Ray& r, const Material& m) const;
    void shade_mirror(Ray& r, const Material& m) const;
    void shade_glass(Ray& r, const Material& m) const;
    void shade_dielectric(Ray& r, const Material& m) const;
    void shade_with(Ray& r, const Material& m) const;
    // The function materials (mat_func.h): mat_brdf.cpp, mat_aniso.cpp, mat_ashik.cpp,
    // mat_wgmdf.cpp.
    void shade_brdf(Ray& r, const Material& m) const;  // plasfunc ... transdata
    void shade_brtdf(Ray& r, const Material& m) const; // BRTDfunc
    void shade_aniso(Ray& r, const Material& m) const; // plastic2, metal2, trans2
    void shade_ashik(Ray& r, const Material& m) const; // ashik2
    void shade_wgmdf(Ray& r, const Material& m) const; // WGMDfunc
    void shade_mixture(Ray& r, const Material& m) const; // a mixture of two materials
    void pass_through(Ray& r) const; // Radiance's raytrans()
    void shade_antimatter(Ray& r, const Material& m) const; // Radiance's m_clip()
    // An illum's or mirror's alternate material, or pass_through() for void.
    void shade_alternate(Ray& r, const Material& m) const;
};

} // namespace rt
