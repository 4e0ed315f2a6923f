// source.cpp: light sources after Radiance's source.c and virtuals.c: the emitters a scene holds,
// their mirror images (-dr), and distant sources seen by rays that leave the scene.
#include "rtrace_core/render.h"

#include "rtrace_core/error.h"

#include <cmath>

namespace rt {

void Renderer::make_sources() {
    surf_source_.assign(scene_.surfaces.size(), -1);
    for (const auto& s : scene_.surfaces) {
        const Material& m = *s.mat;
        if (!m.is_emitter()) continue;
        if (m.color.is_black()) continue;
        LightSource ls;
        ls.surf = s.index;
        ls.mat = &m;
        ls.radiance = m.color;
        if (m.type == MatType::Glow) {
            if (s.type == SurfType::Source)
                ls.flags |= LightSource::kSkip;
            else if (m.maxrad > kFtiny) {
                ls.flags |= LightSource::kProx;
                ls.maxrad = m.maxrad;
            } else
                continue; // maxrad 0 or negative: never a direct source
        }
        if (m.type == MatType::Spotlight) {
            ls.flags |= LightSource::kSpot;
            ls.aim = m.spot_dir;
            ls.flen = normalize(ls.aim);
            ls.spot_cos = std::cos(m.spot_angle * kPi / 360.0);
        }
        switch (s.type) {
        case SurfType::Source: {
            ls.flags |= LightSource::kDistant;
            ls.loc = s.p0;
            double half = s.r0 * kPi / 360.0;
            ls.ss2 = 2 * kPi * (1 - std::cos(half));
            Vec3 u = perpendicular(s.p0);
            Vec3 v = cross(s.p0, u);
            ls.su = u * std::tan(half);
            ls.sv = v * std::tan(half);
            break;
        }
        case SurfType::Sphere:
            ls.flags |= LightSource::kSphere;
            ls.loc = s.p0;
            ls.radius = s.r0;
            ls.ss2 = kPi * s.r0 * s.r0;
            ls.su = Vec3(0.7236 * s.r0, 0, 0);
            ls.sv = Vec3(0, 0.7236 * s.r0, 0);
            break;
        case SurfType::Polygon: {
            ls.flags |= LightSource::kFlat;
            ls.normal = s.normal;
            ls.ss2 = s.area;
            const auto& v = s.verts;
            if (v.size() == 4) {
                ls.su = (v[1] + v[2] - v[0] - v[3]) * 0.25;
                ls.sv = (v[3] + v[2] - v[0] - v[1]) * 0.25;
                ls.loc = (v[0] + v[1] + v[2] + v[3]) * 0.25;
            } else {
                // Generic polygon: the bounding rectangle in its plane, along its longest edge.
                Vec3 u;
                double best = -1;
                for (size_t i = 0; i < v.size(); ++i) {
                    Vec3 e = v[(i + 1) % v.size()] - v[i];
                    if (length2(e) > best) {
                        best = length2(e);
                        u = e;
                    }
                }
                normalize(u);
                Vec3 w = cross(s.normal, u);
                double umin = kHuge, umax = -kHuge, wmin = kHuge, wmax = -kHuge;
                for (auto& p : v) {
                    umin = std::min(umin, dot(p, u));
                    umax = std::max(umax, dot(p, u));
                    wmin = std::min(wmin, dot(p, w));
                    wmax = std::max(wmax, dot(p, w));
                }
                ls.loc =
                    u * (0.5 * (umin + umax)) + w * (0.5 * (wmin + wmax)) + s.normal * s.offset;
                ls.su = u * (0.5 * (umax - umin));
                ls.sv = w * (0.5 * (wmax - wmin));
                // The rectangle is only a frame: each piece of it is clipped to the outline, so
                // the pieces' areas add up to the polygon's (sampling the rectangle and losing
                // the samples that miss a triangle would lose half its light).
                ls.flags |= LightSource::kClip;
                for (auto& p : v) {
                    ls.poly_u.push_back((dot(p, u) - 0.5 * (umin + umax)) /
                                        std::max(0.5 * (umax - umin), 1e-300));
                    ls.poly_v.push_back((dot(p, w) - 0.5 * (wmin + wmax)) /
                                        std::max(0.5 * (wmax - wmin), 1e-300));
                }
            }
            has_area_sources_ = true;
            break;
        }
        case SurfType::Ring: {
            ls.flags |= LightSource::kFlat | LightSource::kCircle;
            ls.normal = s.normal;
            ls.loc = s.p0;
            ls.ss2 = s.area;
            Vec3 u = perpendicular(s.normal);
            ls.su = u * s.r1;
            ls.sv = cross(s.normal, u) * s.r1;
            has_area_sources_ = true;
            break;
        }
        case SurfType::Cylinder: {
            ls.flags |= LightSource::kCylinder;
            Vec3 axis = s.p1 - s.p0;
            ls.length = normalize(axis);
            ls.loc = (s.p0 + s.p1) * 0.5;
            ls.su = axis * (0.5 * ls.length);
            ls.radius = s.r0;
            ls.ss2 = 2 * s.r0 * ls.length;
            has_area_sources_ = true;
            break;
        }
        default:
            continue; // rejected by the scene reader
        }
        if (surf_source_[s.index] < 0) surf_source_[s.index] = static_cast<int>(sources_.size());
        sources_.push_back(ls);
    }
}

void Renderer::make_virtual_sources() {
    // Generation g holds the mirror images of generation g-1 (Radiance's -dr relays): a shadow ray
    // aimed at a virtual source is reflected by its mirror toward the source it images.
    size_t begin = 0, end = sources_.size();
    for (int gen = 1; gen <= opt_.dr && begin < end; ++gen) {
        for (const auto& s : scene_.surfaces) {
            if (s.mat->type != MatType::Mirror || !s.is_flat()) continue;
            const Vec3 n = s.normal;
            const double d = s.offset;
            for (size_t i = begin; i < end; ++i) {
                const LightSource src = sources_[i];
                if (src.flags & LightSource::kSkip) continue;
                if (src.surf == s.index) continue; // a mirror does not image its own images
                LightSource vs = src;
                vs.flags |= LightSource::kVirtual;
                vs.surf = s.index;
                vs.parent = static_cast<int>(i);
                vs.mirror_n = n;
                vs.mirror_d = d;
                vs.mirror_color = s.mat->color;
                if (src.flags & LightSource::kVirtual)
                    vs.radiance = src.radiance * src.mirror_color;
                auto mirror_dir = [&](const Vec3& v) { return v - n * (2 * dot(v, n)); };
                if (src.flags & LightSource::kDistant) {
                    if (dot(src.loc, n) <= kFtiny) continue; // source behind the mirror
                    vs.loc = mirror_dir(src.loc);
                } else {
                    double h = dot(src.loc, n) - d;
                    if (h <= kFtiny) continue;
                    vs.loc = src.loc - n * (2 * h);
                }
                vs.normal = mirror_dir(src.normal);
                vs.su = mirror_dir(src.su);
                vs.sv = mirror_dir(src.sv);
                vs.aim = mirror_dir(src.aim);
                sources_.push_back(vs);
                if (sources_.size() > 4096)
                    throw Error(ErrorKind::User, "too many virtual sources (reduce -dr)");
            }
        }
        begin = end;
        end = sources_.size();
    }
}

bool Renderer::source_hit(Ray& r) const {
    int glow = -1, found = -1;
    for (size_t i = 0; i < sources_.size(); ++i) {
        const LightSource& s = sources_[i];
        if ((s.flags & (LightSource::kDistant | LightSource::kVirtual)) != LightSource::kDistant)
            continue;
        if (r.src >= 0 && static_cast<int>(i) != r.src) continue;
        if (2 * kPi * (1 - dot(s.loc, r.dir)) > s.ss2) continue;
        if (r.src >= 0) {
            found = static_cast<int>(i);
            break;
        }
        if (s.flags & LightSource::kSkip) {
            if (glow < 0) glow = static_cast<int>(i);
            continue;
        }
        found = static_cast<int>(i);
        break;
    }
    if (found < 0) found = glow;
    if (found < 0) return false;
    const LightSource& s = sources_[found];
    r.hit.surf = s.surf;
    r.hit.normal = -r.dir;
    r.hit.point = r.org + r.dir * kHuge;
    r.t = kHuge;
    shade_light(r, *s.mat);
    return true;
}

} // namespace rt
