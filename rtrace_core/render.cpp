// render.cpp: the tracing core after Radiance's raytrace.c: rays, their children, and the dispatch
// of a hit to its material's shading (one material family per mat_*.cpp, sources in source.cpp).
#include "rtrace_core/render.h"

#include "rtrace_core/instance.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace rt {
namespace {

constexpr int kMaxRayDepth = 100;

} // namespace

double Ray::primary_dist() const {
    double d = t < kHuge ? t : 0;
    for (const Ray* p = parent; p; p = p->parent)
        d += p->t < kHuge ? p->t : 0;
    return d;
}

namespace {
std::atomic<uint64_t> g_renderers{0};

bool turns(const Material& m) {
    return m.type == MatType::Dielectric || m.type == MatType::Interface;
}

// Whether anything in a scene (its instances included) turns a ray (dielectric, interface) or
// cuts surfaces away (antimatter).
bool has_turn_or_cut(const Scene& s, bool& cut) {
    bool turn = false;
    for (const auto& m : s.materials) {
        turn = turn || turns(*m);
        cut = cut || m->type == MatType::Antimatter;
    }
    for (const auto& in : s.instances)
        if (in->obj) turn = has_turn_or_cut(in->obj->scene, cut) || turn;
    return turn;
}

} // namespace

// Shadow rays stop early (Ray::block_lim) at plastic and metal: a shadow ray that hits one (either
// side, with -bv+) is black, and whatever lies nearer only passes it straight on (glass, trans, an
// illum's alternate), is black itself (another source, a mirror that does not relay its source)
// or is its source, beyond the limit. What could turn it (dielectric, interface) is boxed: the
// early stop holds only before the ray enters such a box. Not with antimatter in the scene.
void Renderer::make_shadow_blockers() {
    blocks_.clear();
    turn_lo_.clear();
    turn_hi_.clear();
    bool cut = false;
    has_turn_or_cut(scene_, cut);
    if (!opt_.backvis || cut) return;
    auto add_box = [&](Vec3 lo, Vec3 hi) {
        const double pad = 1e-6 * (length(hi - lo) + 1);
        turn_lo_.push_back(lo - Vec3(pad, pad, pad));
        turn_hi_.push_back(hi + Vec3(pad, pad, pad));
    };
    for (const Surface& f : scene_.surfaces) {
        if (!turns(*f.mat)) continue;
        Vec3 lo, hi;
        surface_bounds(f, lo, hi);
        add_box(lo, hi);
    }
    for (const auto& in : scene_.instances) {
        bool c = false;
        if ((in->mod && turns(*in->mod)) || (in->obj && has_turn_or_cut(in->obj->scene, c)))
            add_box(in->lo, in->hi);
    }
    if (turn_lo_.size() > 32) return; // testing them all would cost about what it saves
    blocks_.assign(scene_.surfaces.size(), 0);
    for (size_t i = 0; i < scene_.surfaces.size(); ++i) {
        const MatType t = scene_.surfaces[i].mat->type;
        blocks_[i] = t == MatType::Plastic || t == MatType::Metal;
    }
}

double Renderer::before_turn(const Vec3& org, const Vec3& dir, double lim) const {
    for (size_t i = 0; i < turn_lo_.size() && lim > 0; ++i) {
        double t0 = 0, t1 = lim;
        for (int a = 0; a < 3; ++a) {
            const double inv = 1.0 / dir[a];
            double ta = (turn_lo_[i][a] - org[a]) * inv, tb = (turn_hi_[i][a] - org[a]) * inv;
            if (ta > tb) std::swap(ta, tb);
            t0 = ta > t0 ? ta : t0; // a NaN (0 x inf in the slab's plane) leaves them alone
            t1 = tb < t1 ? tb : t1;
        }
        if (t0 <= t1) lim = t0;
    }
    return lim;
}

Renderer::Renderer(const Scene& scene, const RenderOptions& opt)
    : scene_(scene), serial_(++g_renderers), opt_(opt) {
    bvh_.build(scene);
    make_shadow_blockers();
    for (auto& m : scene.materials)
        if (m->type == MatType::Glass || m->type == MatType::Dielectric ||
            m->type == MatType::Interface || (m->type == MatType::Trans && m->trans > 0) ||
            (m->type == MatType::Illum) || m->type == MatType::TransFunc ||
            m->type == MatType::TransData || m->type == MatType::BrtdFunc ||
            m->type == MatType::Trans2 || m->type == MatType::WgmdFunc ||
            m->type == MatType::Mixture)
            has_transparency_ = true;
    make_sources();
    if (opt_.dr > 0) make_virtual_sources();
    ambient_ = make_ambient(*this);
}

Renderer::~Renderer() = default;

std::string Renderer::engaged() const {
    size_t nreal = 0, nvirt = 0, ndist = 0;
    for (auto& s : sources_) {
        if (s.flags & LightSource::kSkip) continue;
        if (s.flags & LightSource::kVirtual)
            ++nvirt;
        else
            ++nreal;
        if (s.flags & LightSource::kDistant) ++ndist;
    }
    std::string e =
        std::to_string(nreal) + " light sources (" + std::to_string(ndist) + " distant)";
    if (nvirt) e += ", " + std::to_string(nvirt) + " virtual (mirror)";
    e += has_area_sources_ && opt_.ds > kFtiny ? ", source subdivision" : ", no source subdivision";
    e += has_transparency_ ? ", transmission" : ", no transmission";
    e += opt_.ab > 0 ? ", ambient -ab " + std::to_string(opt_.ab) : ", no ambient calculation";
    return e;
}

std::vector<std::string> Renderer::warnings() const {
    bool direct = false;
    for (auto& s : sources_)
        direct = direct || !(s.flags & LightSource::kSkip);
    // A glow that is no direct source (no proximity radius, or distant) still lights the scene
    // through interreflection, as stock counts it.
    bool indirect = false;
    if (opt_.ab > 0)
        for (auto& s : scene_.surfaces)
            indirect = indirect || (s.mat->type == MatType::Glow && !s.mat->color.is_black());
    if (direct || indirect) return {};
    return {"no light sources found"};
}

std::vector<std::string> Renderer::render_warnings() const {
    if (stats_.primary_rays.load() == 0 || stats_.primary_hit.load()) return {};
    return {"no ray from the view met the scene: the picture is black (is the view outside the "
            "scene, or the scene scaled to nothing?)"};
}

int specular_samples(const RenderOptions& opt, const Ray& parent, Ray& child) {
    if (!(opt.ss > 1.5)) return 1;
    int n = static_cast<int>(opt.ss * parent.weight + 0.5);
    if (child.weight <= opt.lw * n) n = static_cast<int>(child.weight / opt.lw);
    if (n <= 1) return 1;
    child.coef *= 1.0 / n;
    child.weight /= n;
    return n;
}

bool Renderer::spawn(Ray& c, const Ray& p, unsigned type, const Color& coef) const {
    c.org = p.org + p.dir * p.t;
    c.org = p.hit.point;
    c.skip = p.hit.surf;
    c.parent = &p;
    c.rng = p.rng;
    c.clip = (type & (kShadow | kReflected | kAmbientRay | kSpecular)) ? p.clip : p.newclip;
    c.newclip = c.clip;
    c.rtype = type;
    c.crtype = p.crtype | type;
    // Reflection depth as Radiance's rayorigin() counts it (RAYREFL: shadow, reflected, ambient and
    // specular rays): refracted and transmitted rays keep their parent's level, and the falling
    // weight of a physical material ends their chains. A straight-through transmission whose
    // coefficient is above 1 (a non-physical colour, which the scene reader warns of) keeps its
    // parent's weight, so a stack of such surfaces would branch without end, millions of rays a
    // pixel: it counts as a reflection, so that -lr bounds it. Stock rpict has no such bound.
    const bool amplifying = type == kTransmitted && intens(coef) > 1;
    const unsigned counted = kShadow | kReflected | kAmbientRay | kSpecular;
    c.level = p.level + ((type & counted) || amplifying ? 1 : 0);
    c.amb_level = p.amb_level;
    c.depth = p.depth + 1;
    c.coef = coef;
    c.weight = p.weight * std::min(1.0, intens(coef));
    c.ext = p.ext;
    c.src = (c.crtype & kShadow) ? p.src : -1;
    c.tmax = 0;
    c.col = Color();
    c.t = kHuge;
    // Transmission and shadow rays do not count as reflections, so coincident transparent surfaces
    // could pass a ray back and forth forever: no tree gets deeper than this.
    if (c.depth > kMaxRayDepth) return false;
    if (c.crtype & kShadow) return true;
    if (opt_.lr <= 0) { // Russian roulette
        if (opt_.lr < 0 && c.level > -opt_.lr) return false;
        if (c.weight >= opt_.lw) return true;
        if (opt_.lw <= 0) return false;
        if (p.rng->next() > c.weight / opt_.lw) return false;
        c.coef *= opt_.lw / c.weight;
        c.weight = opt_.lw;
        return true;
    }
    return c.level <= opt_.lr && c.weight >= opt_.lw;
}

Ray Renderer::primary(const Vec3& org, const Vec3& dir, double tmax, Rng* rng) const {
    Ray r;
    r.org = org;
    r.dir = dir;
    r.tmax = tmax;
    r.rng = rng;
    r.rtype = r.crtype = kPrimary;
    return r;
}

void Renderer::trace(Ray& r) const {
    stats_.rays.add();
    r.col = Color();
    Hit h;
    const double lim =
        r.block_lim > 0 && !blocks_.empty() ? before_turn(r.org, r.dir, r.block_lim) : 0.0;
    const bool found =
        lim > 0 ? bvh_.occluded_or_hit(r.org, r.dir, r.tmax, r.skip, lim, blocks_.data(), h)
                : bvh_.intersect(r.org, r.dir, r.tmax, r.skip, h);
    if (found) {
        r.t = h.t;
        r.hit = h;
        if (r.clip && r.clip->has(hit_material(scene_, h)))
            pass_through(r); // cut away by antimatter the ray is inside
        else
            shade(r);
    } else {
        r.t = kHuge;
        r.hit = Hit();
        if (r.tmax <= 0) source_hit(r);
    }
    if (!r.ext.is_black() && r.t < kHuge)
        for (int c = 0; c < 3; ++c)
            r.col[c] *= std::exp(-r.ext[c] * r.t);
}

void Renderer::shade(Ray& r) const {
    const Material& m = *hit_material(scene_, r.hit);
    if (m.type == MatType::Antimatter) return shade_antimatter(r, m); // seen from either side
    if (!opt_.backvis && dot(r.dir, r.hit.normal) > 0 && !m.is_emitter()) {
        pass_through(r);
        return;
    }
    if (opt_.irradiance && !(r.crtype & ~(kPrimary | kTransmitted)) && !m.is_emitter() &&
        m.type != MatType::Glass && m.type != MatType::Dielectric && m.type != MatType::Interface &&
        m.type != MatType::Mirror) {
        // rpict -i: a white Lambertian surface in place of the material, times pi = irradiance.
        static const Material lamb = [] {
            Material l;
            l.type = MatType::Plastic;
            l.name = "Lambertian";
            l.color = Color(1, 1, 1);
            return l;
        }();
        shade_normal(r, lamb);
        r.col *= kPi;
        return;
    }
    shade_with(r, m);
}

void Renderer::shade_with(Ray& r, const Material& m) const {
    switch (m.type) {
    case MatType::Plastic:
    case MatType::Metal:
    case MatType::Trans:
        shade_normal(r, m);
        break;
    case MatType::Mirror:
        shade_mirror(r, m);
        break;
    case MatType::Glass:
        shade_glass(r, m);
        break;
    case MatType::Dielectric:
    case MatType::Interface:
        shade_dielectric(r, m);
        break;
    case MatType::Light:
    case MatType::Illum:
    case MatType::Glow:
    case MatType::Spotlight:
        shade_light(r, m);
        break;
    case MatType::Antimatter:
        shade_antimatter(r, m);
        break;
    case MatType::PlasFunc:
    case MatType::MetFunc:
    case MatType::TransFunc:
    case MatType::PlasData:
    case MatType::MetData:
    case MatType::TransData:
        shade_brdf(r, m);
        break;
    case MatType::BrtdFunc:
        shade_brtdf(r, m);
        break;
    case MatType::Plastic2:
    case MatType::Metal2:
    case MatType::Trans2:
        shade_aniso(r, m);
        break;
    case MatType::Ashik2:
        shade_ashik(r, m);
        break;
    case MatType::WgmdFunc:
        shade_wgmdf(r, m);
        break;
    case MatType::Mixture:
        shade_mixture(r, m);
        break;
    }
}

void Renderer::pass_through(Ray& r) const {
    Ray tr;
    if (!spawn(tr, r, kTransmitted, Color(1, 1, 1))) return;
    tr.weight = r.weight;
    tr.coef = Color(1, 1, 1);
    tr.dir = r.dir;
    if (r.tmax > 0) {
        tr.tmax = r.tmax - r.t;
        if (tr.tmax <= 0) return;
    }
    trace(tr);
    r.col = tr.col;
}

// What an illum or mirror shows where it is not the source a ray aims at: its alternate material,
// or nothing ("void", and an illum without one) so that the ray passes through.
void Renderer::shade_alternate(Ray& r, const Material& m) const {
    if (m.alt)
        shade_with(r, *m.alt);
    else
        pass_through(r);
}

} // namespace rt
