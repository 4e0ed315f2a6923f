// direct.cpp: the direct calculation after Radiance's source.c/srcsamp.c: sources partitioned by
// -ds, jittered by -dj, mirror images culled where their mirror is missed, contributions sorted
// and shadow-tested adaptively by -dt and -dc, through a shadow cache.
#include "rtrace_core/render.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace rt {
namespace {

struct Contr {
    Color coef, val;
    Vec3 dir;
    int src;
    double brt;
    double lim; // a surface hit before this distance lies between the point and the source
};

// Square [-1,1]^2 to disk, radially, so partition centres and jittered points stay on a disk
// source (Radiance's "circular aberration" correction).
inline void square_to_disk(double& u, double& v) {
    double r = std::max(std::fabs(u), std::fabs(v));
    double l = std::sqrt(u * u + v * v);
    if (l > 0) {
        u *= r / l;
        v *= r / l;
    }
}

// Area (in the source's u,v units) and centroid of a polygon clipped to the rectangle
// [u0,u1] x [v0,v1] (Sutherland-Hodgman against the four sides; the shoelace formula stays exact
// for the degenerate edges a concave outline leaves).
double clip_area(const std::vector<double>& pu, const std::vector<double>& pv, double u0, double u1,
                 double v0, double v1, double& cu, double& cv) {
    thread_local std::vector<double> au, av, bu, bv;
    au.assign(pu.begin(), pu.end());
    av.assign(pv.begin(), pv.end());
    auto clip = [&](int axis, double lim, bool keep_above) {
        bu.clear();
        bv.clear();
        size_t n = au.size();
        for (size_t i = 0; i < n; ++i) {
            size_t j = (i + 1) % n;
            double ci = axis == 0 ? au[i] : av[i], cj = axis == 0 ? au[j] : av[j];
            bool ini = keep_above ? ci >= lim : ci <= lim, inj = keep_above ? cj >= lim : cj <= lim;
            if (ini) {
                bu.push_back(au[i]);
                bv.push_back(av[i]);
            }
            if (ini != inj) {
                double t = (lim - ci) / (cj - ci);
                bu.push_back(au[i] + t * (au[j] - au[i]));
                bv.push_back(av[i] + t * (av[j] - av[i]));
            }
        }
        std::swap(au, bu);
        std::swap(av, bv);
    };
    clip(0, u0, true);
    if (!au.empty()) clip(0, u1, false);
    if (!au.empty()) clip(1, v0, true);
    if (!au.empty()) clip(1, v1, false);
    double a = 0, sx = 0, sy = 0;
    for (size_t i = 0, n = au.size(); i < n; ++i) {
        size_t j = (i + 1) % n;
        double c = au[i] * av[j] - au[j] * av[i];
        a += c;
        sx += (au[i] + au[j]) * c;
        sy += (av[i] + av[j]) * c;
    }
    if (std::fabs(a) < 1e-15) return 0;
    cu = sx / (3 * a);
    cv = sy / (3 * a);
    return std::fabs(0.5 * a);
}

bool inside_uv(const std::vector<double>& pu, const std::vector<double>& pv, double u, double v) {
    bool in = false;
    for (size_t i = 0, j = pu.size() - 1; i < pu.size(); j = i++)
        if ((pv[i] > v) != (pv[j] > v) &&
            u < pu[j] + (v - pv[j]) * (pu[i] - pu[j]) / (pv[i] - pv[j]))
            in = !in;
    return in;
}

// -ds for a flat source seen from distance d by a ray of weight w: halves the longer side of the
// pieces (nu x nv, at most 64) until each piece's size x w / ds is no more than d.
void flat_divisions(const LightSource& s, double d, double w, double ds, int& nu, int& nv) {
    const double lu = 2 * length(s.su), lv = 2 * length(s.sv);
    while (nu * nv * 2 <= 64) {
        double pu = lu / nu, pv = lv / nv;
        if (std::max(pu, pv) * w / ds <= d) break;
        if (pu >= pv)
            nu *= 2;
        else
            nv *= 2;
    }
}

// Whether a point X of a flat mirror's plane lies on the mirror: a shadow ray toward one of its
// virtual sources that crosses the plane elsewhere cannot reach that source (stock Radiance culls
// these by the virtual source's spot cone; this is the exact test).
bool on_mirror(const Surface& m, const Vec3& X) {
    if (m.type == SurfType::Ring) {
        const double d2 = length2(X - m.p0);
        return d2 <= m.r1 * m.r1 && d2 >= m.r0 * m.r0;
    }
    if (m.type != SurfType::Polygon || m.verts.size() < 3) return true;
    // Crossing test in the plane of the two axes the normal leans on least.
    const Vec3 an(std::fabs(m.normal.x), std::fabs(m.normal.y), std::fabs(m.normal.z));
    const int drop = an.x >= an.y && an.x >= an.z ? 0 : an.y >= an.z ? 1 : 2;
    const int a = drop == 0 ? 1 : 0, b = drop == 2 ? 1 : 2;
    const double u = X[a], v = X[b];
    bool in = false;
    const auto& p = m.verts;
    for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        if ((p[i][b] > v) != (p[j][b] > v) &&
            u < p[j][a] + (v - p[j][b]) * (p[i][a] - p[j][a]) / (p[i][b] - p[j][b]))
            in = !in;
    return in;
}

// Radiance's shadow cache (source.c, SHADCACHE), per thread: for each source and patch of
// directions (local sources) or of positions across the beam (distant ones), the opaque surface
// that last blocked a shadow ray. A shadow ray that hits it before the source is blocked whatever
// it hits first, so testing that one surface gives what tracing would: the picture does not depend
// on the cache. For a virtual source only what lies before its mirror counts (the ray turns
// there). Not where shadow rays pass through back faces (-bv-); a ray that may meet a refracting surface (dielectric: its
// shadow rays turn) before the blocker is traced.
class ShadowCache {
  public:
    static ShadowCache& get(const Renderer& ren) {
        thread_local ShadowCache c;
        if (c.owner_ != ren.serial()) c.reset(ren);
        return c;
    }
    bool on() const { return on_; }
    // The slot for a shadow ray from p toward source s (nullptr: not cached).
    int* slot(const LightSource& s, int src, const Vec3& p, const Vec3& dir) {
        if (!on_) return nullptr;
        int64_t a, b;
        if (s.flags & LightSource::kDistant) { // position across the beam
            const Vec3 u = perpendicular(dir), v = cross(dir, u);
            a = static_cast<int64_t>(std::floor(dot(p, u) / cell_));
            b = static_cast<int64_t>(std::floor(dot(p, v) / cell_));
        } else { // direction from the source, octahedral map
            const double l1 = std::fabs(dir.x) + std::fabs(dir.y) + std::fabs(dir.z);
            double x = -dir.x / l1, y = -dir.y / l1;
            if (dir.z > 0) { // the lower half folds out
                const double fx = (1 - std::fabs(y)) * (x >= 0 ? 1 : -1);
                y = (1 - std::fabs(x)) * (y >= 0 ? 1 : -1);
                x = fx;
            }
            a = static_cast<int64_t>((x + 1) * (kDirCells / 2));
            b = static_cast<int64_t>((y + 1) * (kDirCells / 2));
        }
        const uint64_t key = (static_cast<uint64_t>(src) << 42) ^
                             (static_cast<uint64_t>(a & 0x1FFFFF) << 21) ^
                             static_cast<uint64_t>(b & 0x1FFFFF);
        uint64_t h = key * 0x9E3779B97F4A7C15ull;
        Entry& e = table_[(h >> 52) & (kSlots - 1)];
        if (e.key != key) {
            e.key = key;
            e.surf = -1;
        }
        return &e.surf;
    }
    // Whether the segment from org along dir to distance t may cross a refracting surface.
    bool may_refract(const Vec3& org, const Vec3& dir, double t) const {
        for (size_t i = 0; i < lo_.size(); ++i) {
            double t0 = 0, t1 = t;
            for (int a = 0; a < 3 && t0 <= t1; ++a) {
                const double inv = 1.0 / dir[a];
                double ta = (lo_[i][a] - org[a]) * inv, tb = (hi_[i][a] - org[a]) * inv;
                if (ta > tb) std::swap(ta, tb);
                if (!(ta == ta)) ta = -kHuge; // 0 x inf in a slab the ray runs along
                if (!(tb == tb)) tb = kHuge;
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            if (t0 <= t1) return true;
        }
        return false;
    }
    // Whether surface i blocks every shadow ray that crosses it.
    bool opaque(int i) const {
        if (i < 0 || i >= static_cast<int>(scene_->surfaces.size())) return false;
        const MatType t = scene_->surfaces[static_cast<size_t>(i)].mat->type;
        return t == MatType::Plastic || t == MatType::Metal;
    }

  private:
    static constexpr int kSlots = 4096, kDirCells = 64;
    struct Entry {
        uint64_t key = ~0ull;
        int surf = -1;
    };
    uint64_t owner_ = 0; // the renderer's serial
    const Scene* scene_ = nullptr;
    bool on_ = false;
    double cell_ = 1;
    std::vector<Entry> table_;
    std::vector<Vec3> lo_, hi_; // bounds of the refracting surfaces (a few, slightly widened)

    void reset(const Renderer& ren) {
        owner_ = ren.serial();
        scene_ = &ren.scene();
        on_ = ren.options().backvis;
        lo_.clear();
        hi_.clear();
        for (const Surface& f : scene_->surfaces) {
            if (f.mat->type != MatType::Dielectric && f.mat->type != MatType::Interface) continue;
            Vec3 lo, hi;
            surface_bounds(f, lo, hi);
            const double pad = 1e-6 * (length(hi - lo) + 1);
            lo_.push_back(lo - Vec3(pad, pad, pad));
            hi_.push_back(hi + Vec3(pad, pad, pad));
        }
        if (lo_.size() > 64) on_ = false; // testing them all costs about as much as tracing
        cell_ = (scene_->cube_size > 0 ? scene_->cube_size : 1.0) / 64;
        table_.assign(kSlots, Entry());
    }
};

// The second half of Radiance's direct(): contributions sorted, the brightest shadow-tested until
// what is left to test falls below -dt of the value so far (-dc: how many ahead count), the rest
// added at the hit rate of those tested.
void test_shadows(const Renderer& ren, Ray& r, std::vector<Contr>& cs, double w) {
    const RenderOptions& opt = ren.options();
    std::sort(cs.begin(), cs.end(), [](const Contr& a, const Contr& b) {
        if (a.brt != b.brt) return a.brt > b.brt;
        return a.src < b.src;
    });
    size_t ncnts = cs.size();
    while (ncnts > 0 && cs[ncnts - 1].brt <= 0)
        --ncnts;
    if (ncnts == 0) {
        return;
    }
    // Tail sums: tail[k] = sum of brt over k..ncnts-1, in a buffer per thread and nesting depth
    // (no allocation per call).
    thread_local std::deque<std::vector<double>> tails; // growing keeps the outer ones in place
    thread_local int tail_depth = 0;
    if (tails.size() <= static_cast<size_t>(tail_depth)) tails.resize(tail_depth + 1);
    std::vector<double>& tail = tails[static_cast<size_t>(tail_depth)];
    tail.assign(ncnts + 1, 0.0);
    for (size_t k = ncnts; k-- > 0;)
        tail[k] = tail[k + 1] + cs[k].brt;
    // ncnts^dc, remembered per count for this -dc
    thread_local double check_dc = -1;
    thread_local std::vector<size_t> checks;
    if (check_dc != opt.dc) {
        check_dc = opt.dc;
        checks.clear();
    }
    while (checks.size() <= ncnts)
        checks.push_back(
            static_cast<size_t>(std::pow(static_cast<double>(checks.size()), opt.dc) + 0.5));
    const size_t nshadcheck = checks[ncnts];
    struct Nest {
        int& d;
        explicit Nest(int& x) : d(x) { ++d; }
        ~Nest() { --d; }
    } nest(tail_depth);
    const double ourthresh = opt.dt / w;
    ShadowCache& cache = ShadowCache::get(ren);
    size_t sn = 0, nhits = 0;
    for (; sn < ncnts; ++sn) {
        double potential = sn + nshadcheck >= ncnts ? tail[sn] : tail[sn] - tail[sn + nshadcheck];
        if (sn >= 2 && potential < ourthresh * bright(r.col)) break;
        const Contr& k = cs[sn];
        Ray sr;
        if (!ren.spawn(sr, r, kShadow, k.coef)) break;
        sr.dir = k.dir;
        sr.src = k.src;
        sr.block_lim = k.lim;
        int* block = cache.slot(ren.sources()[static_cast<size_t>(k.src)], k.src, sr.org, k.dir);
        double tb = 0;
        if (block && *block >= 0 && ren.bvh().hits(*block, sr.org, sr.dir, k.lim, sr.skip, tb) &&
            !cache.may_refract(sr.org, sr.dir, tb))
            continue; // tested: blocked
        ren.stats().shadow_rays.add();
        ren.trace(sr);
        if (block && intens(sr.col) <= 0 && sr.hit.surf != sr.skip && cache.opaque(sr.hit.surf) &&
            sr.t < k.lim)
            *block = sr.hit.surf;
        Color c = sr.col * k.coef;
        if (intens(sr.col) > 0) ++nhits;
        r.col += c;
    }
    // Untested contributions, scaled by this point's hit rate.
    double prob = sn > 0 ? static_cast<double>(nhits) / sn : 0.5;
    for (; sn < ncnts; ++sn)
        r.col += cs[sn].val * prob;
}

} // namespace

void Renderer::direct(Ray& r, const DirectFn& f) const {
    if (sources_.empty()) return;
    thread_local std::vector<Contr> pool;
    thread_local int depth = 0;
    std::vector<Contr> local;
    std::vector<Contr>& cs = depth == 0 ? pool : local;
    ++depth;
    cs.clear();
    const Vec3 P = r.hit.point;
    const double w = std::max(r.weight, 1e-6);
    const double dj = opt_.dj;
    auto jit = [&]() { return dj > kFtiny ? dj * (1 - 2 * r.rng->next()) : 0.0; };

    for (size_t si = 0; si < sources_.size(); ++si) {
        const LightSource& s = sources_[si];
        if (s.flags & LightSource::kSkip) continue;
        if (s.flags & LightSource::kProx && length2(P - s.loc) > s.maxrad * s.maxrad) continue;
        const bool virt = s.flags & LightSource::kVirtual;
        if (virt && (dot(P, s.mirror_n) - s.mirror_d <= kFtiny || s.surf == r.hit.surf)) continue;
        Color rad = virt ? s.radiance * s.mirror_color : s.radiance;
        const Surface* mirror = virt ? &scene_.surfaces[s.surf] : nullptr;
        auto add = [&](const Vec3& dir, double dom, double dist) {
            double at_mirror = kHuge;
            if (mirror) { // the shadow ray must reach the source through its mirror
                const double dn = dot(dir, s.mirror_n);
                if (dn >= 0) return;
                at_mirror = (s.mirror_d - dot(P, s.mirror_n)) / dn;
                if (at_mirror <= 0 || at_mirror >= dist || !on_mirror(*mirror, P + dir * at_mirror))
                    return;
            }
            if (s.flags & LightSource::kSpot) {
                if (dot(-dir, s.aim) < s.spot_cos) return;
                if (dist < kHuge) dom *= dist * dist / ((dist + s.flen) * (dist + s.flen));
            }
            Color c = f.coef(dir, dom);
            if (intens(c) <= 0) return;
            Contr k;
            k.coef = c;
            k.val = c * rad;
            k.dir = dir;
            k.src = static_cast<int>(si);
            k.brt = bright(k.val);
            const bool round = s.flags & (LightSource::kSphere | LightSource::kCylinder);
            k.lim = round ? std::max(0.0, dist - 2 * s.radius) : dist * (1 - 1e-9);
            if (mirror) k.lim = at_mirror * (1 - 1e-9); // the straight part of its path
            cs.push_back(k);
        };
        if (s.flags & LightSource::kDistant) {
            Vec3 dir = s.loc;
            if (dj > kFtiny) {
                double u = jit(), v = jit();
                square_to_disk(u, v);
                dir = normalized(s.loc + s.su * u + s.sv * v);
            }
            add(dir, s.ss2, kHuge);
        } else if (s.flags & LightSource::kSphere) {
            Vec3 p = s.loc;
            if (dj > kFtiny) p += Vec3(jit(), jit(), jit()) * (0.7236 * s.radius);
            Vec3 dir = p - P;
            double d = normalize(dir);
            if (d <= s.radius) continue; // inside the source
            add(dir, s.ss2 / (d * d), d);
        } else if (s.flags & LightSource::kFlat) {
            Vec3 v = P - s.loc;
            if (dot(v, s.normal) <= 0) continue; // behind the source
            int nu = 1, nv = 1;
            if (opt_.ds > kFtiny) flat_divisions(s, length(v), w, opt_.ds, nu, nv);
            double piece = s.ss2 / (nu * nv);
            const bool clipped = s.flags & LightSource::kClip;
            const double uv_area = length(s.su) * length(s.sv); // world area of one (u,v) unit
            for (int i = 0; i < nu; ++i)
                for (int j = 0; j < nv; ++j) {
                    double pu = -1 + (2 * i + 1.0) / nu + jit() / nu;
                    double pv = -1 + (2 * j + 1.0) / nv + jit() / nv;
                    if (clipped) {
                        double cu = 0, cv = 0;
                        double a = clip_area(s.poly_u, s.poly_v, -1 + 2.0 * i / nu,
                                             -1 + 2.0 * (i + 1) / nu, -1 + 2.0 * j / nv,
                                             -1 + 2.0 * (j + 1) / nv, cu, cv);
                        if (a <= 0) continue;
                        piece = a * uv_area;
                        // The jittered point if it lies on the polygon, else the clipped centroid.
                        if (dj <= kFtiny || !inside_uv(s.poly_u, s.poly_v, pu, pv)) {
                            pu = cu;
                            pv = cv;
                        }
                    }
                    if (s.flags & LightSource::kCircle) square_to_disk(pu, pv);
                    Vec3 dir = s.loc + s.su * pu + s.sv * pv - P;
                    double d = normalize(dir);
                    double cs_ = -dot(dir, s.normal);
                    if (cs_ <= kFtiny || d <= 0) continue;
                    add(dir, piece * cs_ / (d * d), d);
                }
        } else if (s.flags & LightSource::kCylinder) {
            Vec3 axis = normalized(s.su);
            int n = 1;
            if (opt_.ds > kFtiny) {
                double d = length(P - s.loc);
                while (n < 64 && s.length / n * w / opt_.ds > d)
                    n *= 2;
            }
            for (int i = 0; i < n; ++i) {
                double t = -1 + (2 * i + 1.0) / n + jit() / n;
                Vec3 dir = s.loc + s.su * t - P;
                double d = normalize(dir);
                if (d <= s.radius) continue;
                double sn = length(cross(dir, axis));
                add(dir, s.ss2 / n * sn / (d * d), d);
            }
        }
    }
    if (cs.empty()) {
        --depth;
        return;
    }
    test_shadows(*this, r, cs, w);
    --depth;
}

} // namespace rt
