// direct.cpp: the direct calculation after Radiance's source.c/srcsamp.c: sources partitioned by
// -ds, jittered by -dj, contributions sorted and shadow-tested adaptively by -dt and -dc.
#include "rtrace_core/render.h"

#include <algorithm>
#include <cmath>

namespace rt {
namespace {

struct Contr {
    Color coef, val;
    Vec3 dir;
    int src;
    double brt;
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
        auto add = [&](const Vec3& dir, double dom, double dist) {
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
    std::sort(cs.begin(), cs.end(), [](const Contr& a, const Contr& b) {
        if (a.brt != b.brt) return a.brt > b.brt;
        return a.src < b.src;
    });
    size_t ncnts = cs.size();
    while (ncnts > 0 && cs[ncnts - 1].brt <= 0)
        --ncnts;
    if (ncnts == 0) {
        --depth;
        return;
    }
    // Tail sums: tail[k] = sum of brt over k..ncnts-1.
    std::vector<double> tail(ncnts + 1, 0.0);
    for (size_t k = ncnts; k-- > 0;)
        tail[k] = tail[k + 1] + cs[k].brt;
    const size_t nshadcheck =
        static_cast<size_t>(std::pow(static_cast<double>(ncnts), opt_.dc) + 0.5);
    const double ourthresh = opt_.dt / w;
    size_t sn = 0, nhits = 0;
    for (; sn < ncnts; ++sn) {
        double potential = sn + nshadcheck >= ncnts ? tail[sn] : tail[sn] - tail[sn + nshadcheck];
        if (sn >= 2 && potential < ourthresh * bright(r.col)) break;
        const Contr& k = cs[sn];
        Ray sr;
        if (!spawn(sr, r, kShadow, k.coef)) break;
        sr.dir = k.dir;
        sr.src = k.src;
        stats_.shadow_rays.fetch_add(1, std::memory_order_relaxed);
        trace(sr);
        Color c = sr.col * k.coef;
        if (intens(sr.col) > 0) ++nhits;
        r.col += c;
    }
    // Untested contributions, scaled by this point's hit rate.
    double prob = sn > 0 ? static_cast<double>(nhits) / sn : 0.5;
    for (; sn < ncnts; ++sn)
        r.col += cs[sn].val * prob;
    --depth;
}

} // namespace rt
