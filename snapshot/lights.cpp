// lights.cpp: finds the sources and cuts them into pieces small against the scene, as Radiance's
// source subdivision does (-ds), but once per source rather than per shaded point.
#include "snapshot/lights.h"

#include "snapshot/tessellate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rt {
namespace snap {
namespace {

double extent_of(const Surface& s) {
    switch (s.type) {
    case SurfType::Polygon: {
        double e = 0;
        for (auto& a : s.verts)
            for (auto& b : s.verts)
                e = std::max(e, length(a - b));
        return e;
    }
    case SurfType::Sphere:
        return 2 * s.r0;
    case SurfType::Ring:
        return 2 * s.r1;
    default:
        return std::max(length(s.p1 - s.p0), 2 * std::max(s.r0, s.r1));
    }
}

void add_pieces(const Surface& s, Light& L, int li, double size, int max_pieces,
                std::vector<LightPiece>& out) {
    L.first_piece = static_cast<int>(out.size());
    switch (s.type) {
    case SurfType::Polygon: {
        // Diffuse light from a polygon piece is exact whatever its size, so a convex source of up
        // to four corners stays whole; others are cut into their ear-clipped triangles.
        std::vector<Vec3> corners;
        for (size_t i = 0; i < s.verts.size(); ++i) {
            const Vec3& a = s.verts[(i + s.verts.size() - 1) % s.verts.size()];
            const Vec3& b = s.verts[i];
            const Vec3& c = s.verts[(i + 1) % s.verts.size()];
            if (length(cross(b - a, c - b)) > 1e-12 * std::max(1.0, length2(c - a)))
                corners.push_back(b);
        }
        bool convex = corners.size() >= 3 && corners.size() <= 4;
        for (size_t i = 0; convex && i < corners.size(); ++i) {
            const Vec3& a = corners[i];
            const Vec3& b = corners[(i + 1) % corners.size()];
            const Vec3& c = corners[(i + 2) % corners.size()];
            convex = dot(cross(b - a, c - b), s.normal) > 0;
        }
        std::vector<std::vector<Vec3>> polys;
        if (convex) {
            polys.push_back(corners);
        } else {
            for (auto& t : triangulate_polygon(s.verts, s.normal))
                polys.push_back({s.verts[t[0]], s.verts[t[1]], s.verts[t[2]]});
        }
        Vec3 c;
        double area = 0;
        for (auto& poly : polys) {
            LightPiece p;
            p.kind = LightPiece::Flat;
            p.axis = s.normal;
            Vec3 n, cen;
            for (size_t i = 0; i < poly.size(); ++i) {
                n += cross(poly[i] - poly[0], poly[(i + 1) % poly.size()] - poly[0]);
                cen += poly[i];
            }
            p.size = 0.5 * length(n);
            p.pos = cen / static_cast<double>(poly.size());
            p.light = li;
            p.nverts = static_cast<int>(poly.size());
            for (int k = 0; k < 4; ++k)
                p.poly[k] = poly[std::min<size_t>(k, poly.size() - 1)];
            c += p.pos * p.size;
            area += p.size;
            out.push_back(p);
        }
        L.centre = area > 0 ? c / area : s.verts[0];
        break;
    }
    case SurfType::Ring: {
        Vec3 u = perpendicular(s.normal), v = cross(s.normal, u);
        int nr = std::max(1, std::min(8, static_cast<int>(std::ceil((s.r1 - s.r0) / size))));
        int na = std::max(1, std::min(16, static_cast<int>(std::ceil(2 * kPi * s.r1 / size))));
        while (nr * na > max_pieces && na > 3)
            --na;
        // A band off the centre in fewer than 3 sectors would put its piece in the hole.
        if (na < 3 && (s.r0 > 0 || nr > 1)) na = 3;
        for (int i = 0; i < nr; ++i) {
            double ra = s.r0 + (s.r1 - s.r0) * i / nr, rb = s.r0 + (s.r1 - s.r0) * (i + 1) / nr;
            for (int j = 0; j < na; ++j) {
                double a0 = 2 * kPi * j / na, a1 = 2 * kPi * (j + 1) / na, am = 0.5 * (a0 + a1);
                LightPiece p;
                p.kind = LightPiece::Flat;
                double rm = (na == 1 && ra == 0) ? 0 : 0.5 * (ra + rb);
                p.pos = s.p0 + (u * std::cos(am) + v * std::sin(am)) * rm;
                p.axis = s.normal;
                p.size = 0.5 * (a1 - a0) * (rb * rb - ra * ra);
                p.light = li;
                out.push_back(p);
            }
        }
        L.centre = s.p0;
        break;
    }
    case SurfType::Sphere: {
        LightPiece p;
        p.kind = LightPiece::Sphere;
        p.pos = s.p0;
        p.size = s.r0;
        p.light = li;
        out.push_back(p);
        L.centre = s.p0;
        break;
    }
    default: { // cylinder (the only other shape the reader lets emit)
        Vec3 axis = s.p1 - s.p0;
        double h = normalize(axis);
        int n = std::max(1, std::min(max_pieces, static_cast<int>(std::ceil(h / size))));
        for (int i = 0; i < n; ++i) {
            LightPiece p;
            p.kind = LightPiece::Cylinder;
            p.pos = s.p0 + axis * (h * (i + 0.5) / n);
            p.axis = axis;
            p.size = s.r0;
            p.length = h / n;
            p.light = li;
            out.push_back(p);
        }
        L.centre = (s.p0 + s.p1) * 0.5;
        break;
    }
    }
    L.pieces = static_cast<int>(out.size()) - L.first_piece;
}

// Equal-solid-angle directions over a cap of half angle `half` round `dir`: rings of cells.
void add_distant_pieces(Light& L, int li, double piece_deg, std::vector<LightPiece>& out) {
    L.first_piece = static_cast<int>(out.size());
    double omega = 2 * kPi * (1 - std::cos(L.half_angle));
    double piece = piece_deg * kPi / 180;
    int rings = std::max(1, std::min(6, static_cast<int>(std::ceil(L.half_angle / piece))));
    Vec3 u = perpendicular(L.dir), v = cross(L.dir, u);
    // Ring k spans cos from c_k to c_{k+1}, equal steps in cos give equal solid angles per ring
    // per cell when cell counts grow as 1, 6, 12, ...
    std::vector<int> cells;
    int total = 0;
    for (int k = 0; k < rings; ++k) {
        cells.push_back(k == 0 ? 1 : 6 * k);
        total += cells.back();
    }
    double cmin = std::cos(L.half_angle);
    int before = 0;
    for (int k = 0; k < rings; ++k) {
        // The cos boundaries put `before` cells' worth of solid angle inside ring k.
        double c0 = 1 - (1 - cmin) * before / total;
        double c1 = 1 - (1 - cmin) * (before + cells[k]) / total;
        double cm = 0.5 * (c0 + c1);
        double sm = std::sqrt(std::max(0.0, 1 - cm * cm));
        for (int j = 0; j < cells[k]; ++j) {
            double a = 2 * kPi * (j + 0.5 * (k % 2)) / cells[k];
            LightPiece p;
            p.kind = LightPiece::Distant;
            p.pos = normalized(L.dir * (k == 0 ? 1.0 : cm) +
                               (u * std::cos(a) + v * std::sin(a)) * (k == 0 ? 0.0 : sm));
            p.size = omega * 1.0 / total;
            p.light = li;
            out.push_back(p);
        }
        before += cells[k];
    }
    L.pieces = static_cast<int>(out.size()) - L.first_piece;
}

} // namespace

bool visible_material(const Material& m) {
    if (m.type == MatType::Illum) return m.has_alt && m.alt != nullptr;
    return true;
}

bool visible_to_view(const Surface& s) {
    return visible_material(*s.mat);
}

LightSet collect_lights(const Scene& scene, const LightOptions& opt) {
    LightSet set;
    double size = opt.piece_size > 0 ? opt.piece_size : scene.cube_size / 4;
    for (const auto& s : scene.surfaces) {
        if (static_cast<size_t>(s.index) >= opt.lit_surfaces) break; // placed by instances
        const Material& m = *s.mat;
        if (s.type == SurfType::Source) {
            bool shows = m.type == MatType::Light || m.type == MatType::Glow ||
                         m.type == MatType::Spotlight ||
                         (m.type == MatType::Illum && visible_to_view(s));
            if (shows) {
                BackgroundSource b;
                b.surface = s.index;
                b.dir = s.p0;
                b.half_angle = s.r0 * kPi / 360;
                b.cos_half = std::cos(b.half_angle);
                b.radiance = m.color;
                set.background.push_back(b);
            }
        }
        bool source = m.type == MatType::Light || m.type == MatType::Illum ||
                      m.type == MatType::Spotlight ||
                      (m.type == MatType::Glow && m.maxrad > 0 && s.type != SurfType::Source);
        if (!source || m.color.is_black()) continue;
        Light L;
        L.surface = s.index;
        L.radiance = m.color;
        if (m.type == MatType::Glow) L.maxrad = m.maxrad;
        if (m.type == MatType::Spotlight) {
            L.spot = true;
            L.spot_aim = normalized(m.spot_dir);
            L.spot_cos = std::cos(m.spot_angle * kPi / 360);
            L.spot_flen = length(m.spot_dir);
        }
        int li = static_cast<int>(set.lights.size());
        char note[256];
        if (s.type == SurfType::Source) {
            L.distant = true;
            L.dir = s.p0;
            L.half_angle = s.r0 * kPi / 360;
            add_distant_pieces(L, li, opt.distant_piece_deg, set.pieces);
            std::snprintf(note, sizeof(note),
                          "distant source \"%s\" (%s, %.3g deg): %d direction%s", s.name.c_str(),
                          mat_type_name(m.type), s.r0, L.pieces, L.pieces == 1 ? "" : "s");
        } else {
            add_pieces(s, L, li, std::max(size, extent_of(s) / 16), opt.max_pieces_per_light,
                       set.pieces);
            std::snprintf(note, sizeof(note), "source \"%s\" (%s %s): %d point%s", s.name.c_str(),
                          mat_type_name(m.type), surf_type_name(s.type), L.pieces,
                          L.pieces == 1 ? "" : "s");
        }
        set.notes.push_back(note);
        set.lights.push_back(L);
    }
    return set;
}

} // namespace snap
} // namespace rt
