// converter.cpp: rad2pov's materials, surfaces, lights, camera and the POV-Ray file around them.
#include "converter.h"

#include "rtrace_core/error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace rad2pov {

// The handedness flip: Radiance (x, y, z) is POV-Ray <x, z, y>.
rt::Vec3 to_pov(const rt::Vec3& v) {
    return {v.x, v.z, v.y};
}

std::string num(double v) {
    if (std::fabs(v) < 1e-300) return "0";
    char b[40];
    std::snprintf(b, sizeof(b), "%.10g", v);
    return b;
}
// A POV-Ray vector from a Radiance point or direction (mapped).
std::string pvec(const rt::Vec3& v) {
    rt::Vec3 p = to_pov(v);
    return "<" + num(p.x) + ", " + num(p.y) + ", " + num(p.z) + ">";
}
std::string rgb(const rt::Color& c) {
    return "rgb <" + num(c.r) + ", " + num(c.g) + ", " + num(c.b) + ">";
}

// POV-Ray identifiers: letters, digits and underscores, not starting with a digit.
std::string identifier(const std::string& prefix, int index, const std::string& name) {
    std::string id = prefix + std::to_string(index) + "_";
    for (char c : name)
        id += (std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
    return id.substr(0, 40);
}

namespace {

// Radiance's glass: a thin pane of index n and transmissivity tn, with its internal reflections
// summed (ray.html, "glass"), at normal incidence: transmittance and reflectance.
void glass_normal_incidence(double tn, double n, double& t, double& r) {
    double r0 = (n - 1) / (n + 1);
    r0 *= r0;
    double den = 1 - r0 * r0 * tn * tn;
    t = tn * (1 - r0) * (1 - r0) / den;
    r = r0 + r0 * (1 - r0) * (1 - r0) * tn * tn / den;
}

// The POV-Ray finish and pigment for a rough or smooth specular component (plastic, metal, trans).
// Radiance's isotropic Gaussian lobe, spec exp(-tan^2 d / a^2) / (4 pi a^2 sqrt(cos i cos r)),
// peaks at C spec / (4 a^2) for a light of POV colour C, and falls like (cos d)^(2 / a^2):
// POV-Ray's Blinn highlight Ks (N.H)^(1 / roughness) with Ks = spec / (4 a^2) and roughness = a^2 /
// 2 matches both. Roughness 0 is a mirror-like reflection, which POV-Ray traces with `reflection`.
std::string specular_finish(double spec, double rough, bool metallic) {
    if (spec <= 0) return "";
    std::string f;
    if (rough <= 0) {
        f += " reflection { " + num(spec) + (metallic ? " metallic" : "") + " }";
    } else {
        double ks = spec / (4 * rough * rough);
        double pr = std::max(rough * rough / 2, 1e-5); // POV-Ray's lower limit on roughness
        f += " specular " + num(ks) + " roughness " + num(std::min(pr, 1.0)) +
             (metallic ? " metallic" : "");
    }
    return f;
}

} // namespace

// Ear clipping of a planar outline (counter-clockwise about `normal`), for concave outlines and
// Radiance's seamed polygons with holes as well as convex ones. Returns index triples.
std::vector<std::array<size_t, 3>> triangulate(const std::vector<rt::Vec3>& p,
                                               const rt::Vec3& normal) {
    std::vector<std::array<size_t, 3>> out;
    std::vector<size_t> idx(p.size());
    for (size_t i = 0; i < p.size(); ++i)
        idx[i] = i;
    double scale = 0;
    for (auto& v : p)
        scale = std::max(scale, rt::length(v - p[0]));
    const double eps = 1e-12 * scale * scale;
    auto area = [&](size_t a, size_t b, size_t c) {
        return rt::dot(rt::cross(p[b] - p[a], p[c] - p[a]), normal);
    };
    auto inside = [&](size_t q, size_t a, size_t b, size_t c) {
        if (rt::length2(p[q] - p[a]) <= eps || rt::length2(p[q] - p[b]) <= eps ||
            rt::length2(p[q] - p[c]) <= eps)
            return false; // a seam's twin vertex does not block the ear
        return area(a, b, q) >= -eps && area(b, c, q) >= -eps && area(c, a, q) >= -eps;
    };
    while (idx.size() > 3) {
        size_t n = idx.size(), best = n;
        for (size_t i = 0; i < n && best == n; ++i) {
            size_t a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
            if (area(a, b, c) <= eps) continue;
            bool ear = true;
            for (size_t j = 0; j < n && ear; ++j) {
                size_t q = idx[j];
                if (q != a && q != b && q != c && inside(q, a, b, c)) ear = false;
            }
            if (ear) best = i;
        }
        if (best == n) { // degenerate remainder (collinear points): drop the flattest vertex
            double amin = 1e300;
            for (size_t i = 0; i < n; ++i) {
                double ar = std::fabs(area(idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]));
                if (ar < amin) {
                    amin = ar;
                    best = i;
                }
            }
            if (amin > eps) break; // not an outline we can cut; what is left is fanned below
            idx.erase(idx.begin() + static_cast<long>(best));
            continue;
        }
        out.push_back({idx[(best + n - 1) % n], idx[best], idx[(best + 1) % n]});
        idx.erase(idx.begin() + static_cast<long>(best));
    }
    for (size_t i = 1; i + 1 < idx.size(); ++i)
        if (std::fabs(area(idx[0], idx[i], idx[i + 1])) > eps)
            out.push_back({idx[0], idx[i], idx[i + 1]});
    return out;
}


// The POV-Ray material (texture and interior) for a Radiance material, declared once.
std::string Converter::material(const rt::Material* m) {
    auto it = declared_.find(m);
    if (it != declared_.end()) return it->second;
    if (m->type == rt::MatType::Mixture && (m->mix_fore || m->mix_back)) {
        note("mixtures of materials: their first material");
        return declared_[m] = material(m->mix_fore ? m->mix_fore : m->mix_back);
    }
    if (m->pattern)
        note("patterns (brightfunc, colorfunc...) are not converted: their materials keep their "
             "own colour");
    std::string id = identifier(mat_prefix_, m->index, m->name);
    std::string tex, interior;
    const rt::Color& c = m->color;
    double amb = 0; // diffuse reflectance factor, for -av (POV-Ray's ambient = pigment * ambient *
                    // ambient_light)
    switch (m->type) {
    case rt::MatType::Plastic:
    case rt::MatType::Metal: {
        double kd = 1 - m->spec;
        amb = kd;
        tex = "pigment { " + rgb(c) + " } finish { diffuse " + num(kd) +
              specular_finish(m->spec, m->rough, m->type == rt::MatType::Metal);
        if (m->spec > 0 && m->rough > 0)
            note(
                "plastic/metal roughness > 0: highlight only (no blurred reflection of the scene)");
        break;
    }
    case rt::MatType::Trans: {
        // Radiance: diffuse reflection c(1-s)(1-t), specular transmission c(1-s)t ts, diffuse
        // transmission c(1-s)t(1-ts). POV-Ray: filter f passes f * pigment; diffuse Kd, Kb lights
        // the front and back; both are scaled by (1 - f) in POV-Ray, so they are divided by it
        // here.
        double s = m->spec, t = m->trans, ts = m->tspec;
        double f = (1 - s) * t * ts;
        double den = std::max(1 - f, 1e-6);
        double kd = (1 - s) * (1 - t) / den, kb = (1 - s) * t * (1 - ts) / den;
        amb = (1 - s) * (1 - t);
        tex = "pigment { rgbf <" + num(c.r) + ", " + num(c.g) + ", " + num(c.b) + ", " + num(f) +
              "> } finish { diffuse " + num(kd) + ", " + num(kb) +
              specular_finish(s, m->rough, false);
        if (m->rough > 0 && ts > 0)
            note("trans roughness > 0: specular transmission is sharp in POV-Ray");
        break;
    }
    case rt::MatType::Mirror:
        tex = "pigment { rgb 0 } finish { diffuse 0 reflection { " + rgb(c) + " }";
        note("mirror: no virtual light sources (POV-Ray lights nothing through a mirror)");
        break;
    case rt::MatType::Glass: {
        // Radiance's glass does not deflect rays: a filter with the pane's normal-incidence
        // transmittance and reflectance, and no refraction.
        rt::Color t;
        double r = 0;
        for (int k = 0; k < 3; ++k) {
            double tk, rk;
            glass_normal_incidence(c[k], m->rindex, tk, rk);
            t[k] = tk;
            r += rk / 3;
        }
        tex = "pigment { rgbf <" + num(t.r) + ", " + num(t.g) + ", " + num(t.b) +
              ", 1> } finish { diffuse 0 reflection { " + num(r) + " }";
        note("glass: normal-incidence transmittance and reflectance (no angle dependence), no "
             "refraction, as a thin pane");
        break;
    }
    case rt::MatType::Dielectric:
    case rt::MatType::Interface: {
        // Radiance's transmission per unit distance c^d is POV-Ray's exponential fade (fade_power
        // 1001): exp(-(1 - fade_colour) d / fade_distance); fade_distance k makes fade_colour 1 + k
        // ln c.
        double n = m->rindex;
        if (m->type == rt::MatType::Interface) {
            n = m->rindex / std::max(m->rindex2, 1e-6);
            note("interface: one medium of index n1/n2 with the inside colour");
        }
        tex = "pigment { rgbf <1, 1, 1, 1> } finish { diffuse 0 reflection { 0, 1 fresnel on } "
              "conserve_energy";
        interior = "interior { ior " + num(n);
        double worst = 0;
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, -std::log(std::max(c[k], 1e-12)));
        if (worst > 1e-9) {
            double k = 1 / worst;
            rt::Color fc;
            for (int i = 0; i < 3; ++i)
                fc[i] = 1 + k * std::log(std::max(c[i], 1e-12));
            interior += " fade_power 1001 fade_distance " + num(k) + " fade_color " + rgb(fc);
        }
        interior += " }";
        if (m->hartmann != 0) note("dielectric: Hartmann constant (dispersion) ignored");
        note("dielectric: POV-Ray's shadow ray passes straight through (filtered), Radiance's is "
             "refracted (black shadow)");
        break;
    }
    case rt::MatType::Light:
    case rt::MatType::Illum:
    case rt::MatType::Glow:
    case rt::MatType::Spotlight:
        break;
    case rt::MatType::Antimatter: // refused when the scene is read
        break;
    default: // the function materials: their colour, diffuse
        amb = 1;
        tex = "pigment { " + rgb(c) + " } finish { diffuse 1";
        note("function materials (plasfunc ... WGMDfunc): their colour only, diffuse");
        break;
    }
    if (m->type != rt::MatType::Light && m->type != rt::MatType::Illum &&
        m->type != rt::MatType::Glow && m->type != rt::MatType::Spotlight) {
        if (amb > 0 && !opt_.render.av.is_black()) tex += " ambient " + num(amb);
        tex += " }";
    }
    std::string body = m->is_emitter() ? emitter_texture(*m) : "texture { " + tex + " }";
    decl_ << "#declare " << id << " = material { " << body
          << (interior.empty() ? "" : " " + interior) << " }  // " << rt::mat_type_name(m->type)
          << " " << m->name << ", " << m->loc.str() << "\n";
    declared_[m] = id;
    return id;
}

// An emitter seen directly: its radiance as POV-Ray's emission (3.7's name for the old ambient),
// on the front only: Radiance's light, illum, glow and spotlight are black from behind.
std::string Converter::emitter_texture(const rt::Material& m) {
    return "texture { pigment { " + rgb(m.color) +
           " } finish { emission 1 diffuse 0 } } "
           "interior_texture { pigment { rgb 0 } finish { emission 0 diffuse 0 } }";
}

std::string Converter::geometry(const rt::Surface& s) {
    std::ostringstream g;
    switch (s.type) {
    case rt::SurfType::Polygon: {
        // Radiance intersects the plane (normal, offset) and tests the projected outline, so the
        // vertices are projected onto that plane, then cut into triangles: POV-Ray's own polygon
        // drops, without a word, any outline that is not coplanar to within about 1e-10.
        std::vector<rt::Vec3> p;
        for (const rt::Vec3& v : s.verts)
            p.push_back(v - s.normal * (rt::dot(s.normal, v) - s.offset));
        g << "mesh {";
        for (const auto& t : triangulate(p, s.normal))
            g << " triangle { " << pvec(p[t[0]]) << ", " << pvec(p[t[1]]) << ", " << pvec(p[t[2]])
              << " }";
        g << " }";
        break;
    }
    case rt::SurfType::Sphere:
    case rt::SurfType::Bubble:
        g << "sphere { " << pvec(s.p0) << ", " << num(s.r0) << " }";
        break;
    case rt::SurfType::Cone:
    case rt::SurfType::Cup:
        g << "cone { " << pvec(s.p0) << ", " << num(s.r0) << ", " << pvec(s.p1) << ", " << num(s.r1)
          << " open }";
        break;
    case rt::SurfType::Cylinder:
    case rt::SurfType::Tube:
        g << "cylinder { " << pvec(s.p0) << ", " << pvec(s.p1) << ", " << num(s.r0) << " open }";
        break;
    case rt::SurfType::Ring:
        g << "disc { " << pvec(s.p0) << ", " << pvec(s.normal) << ", " << num(s.r1);
        if (s.r0 > 0) g << ", " << num(s.r0);
        g << " }";
        break;
    case rt::SurfType::Source:
        break;
    }
    return g.str();
}

// A Radiance light source (light, spotlight, illum, glow with maxrad > 0 on a polygon, ring or
// sphere) as a POV-Ray area light in Radiance's units.
void Converter::light_for(const rt::Surface& s) {
    const rt::Material& m = *s.mat;
    const int n = std::max(1, opt_.light_samples);
    std::ostringstream l;
    rt::Vec3 centre, ax1, ax2, normal;
    int n1 = 1, n2 = 1;
    bool flat = s.type != rt::SurfType::Sphere;
    double power; // POV-Ray light colour per unit Radiance radiance
    // Grid axes shrunk by (n-1)/n put POV-Ray's end-inclusive grid points at the centres of n
    // cells.
    auto shrink = [](int k) { return k > 1 ? double(k - 1) / k : 0.0; };
    if (s.type == rt::SurfType::Polygon) {
        normal = s.normal;
        const auto& v = s.verts;
        centre = rt::Vec3();
        for (auto& p : v)
            centre += p;
        centre = centre / double(v.size());
        rt::Vec3 e1, e2;
        if (v.size() == 4 &&
            rt::length(v[0] + v[2] - v[1] - v[3]) < 1e-6 * rt::length(v[2] - v[0])) {
            e1 = v[1] - v[0]; // a parallelogram: its own edges
            e2 = v[3] - v[0];
        } else {
            // Any other outline: the rectangle with the same centroid, area and aspect as its
            // bounding box in the plane, aligned with the first edge.
            rt::Vec3 u = rt::normalized(v[1] - v[0]), w = rt::cross(normal, u);
            double u0 = 1e300, u1 = -1e300, w0 = 1e300, w1 = -1e300;
            rt::Vec3 c;
            double a2 = 0;
            for (size_t i = 0; i < v.size(); ++i) {
                u0 = std::min(u0, rt::dot(v[i], u));
                u1 = std::max(u1, rt::dot(v[i], u));
                w0 = std::min(w0, rt::dot(v[i], w));
                w1 = std::max(w1, rt::dot(v[i], w));
                const rt::Vec3 &p = v[i], &q = v[(i + 1) % v.size()];
                double t = rt::dot(rt::cross(p - v[0], q - v[0]), normal);
                c += (v[0] + p + q) * (t / 3);
                a2 += t;
            }
            if (std::fabs(a2) > 0) centre = c / a2;
            double k = std::sqrt(s.area / std::max((u1 - u0) * (w1 - w0), 1e-300));
            e1 = u * ((u1 - u0) * k);
            e2 = w * ((w1 - w0) * k);
            note("polygon light that is not a parallelogram: sampled on a rectangle of equal area");
        }
        double l1 = rt::length(e1), l2 = rt::length(e2);
        n1 = l1 >= l2 ? n : std::max(2, int(std::lround(n * l1 / l2)));
        n2 = l2 >= l1 ? n : std::max(2, int(std::lround(n * l2 / l1)));
        ax1 = e1 * shrink(n1);
        ax2 = e2 * shrink(n2);
        power = s.area / (2 * rt::kPi * fade_ * fade_);
    } else if (s.type == rt::SurfType::Ring) {
        normal = s.normal;
        centre = s.p0;
        rt::Vec3 u = rt::perpendicular(normal), w = rt::cross(normal, u);
        n1 = n2 = n;
        ax1 = u * (2 * s.r1 * shrink(n));
        ax2 = w * (2 * s.r1 * shrink(n));
        power = s.area / (2 * rt::kPi * fade_ * fade_);
        if (s.r0 > 0) note("ring light with a hole: sampled over the whole disc");
    } else { // sphere: seen from any point as a disc of radius r, without an emitter cosine
        centre = s.p0;
        rt::Vec3 u(1, 0, 0), w(0, 1, 0);
        n1 = n2 = n;
        ax1 = u * (2 * s.r0 * shrink(n));
        ax2 = w * (2 * s.r0 * shrink(n));
        power = s.r0 * s.r0 / (2 * fade_ * fade_);
    }
    // A Radiance spotlight's aim vector is as long as its focal distance f, and the solid angle of
    // its samples is scaled by d^2 / (d + f)^2: a light moved back by f along the aim has that
    // falloff.
    rt::Vec3 pos = centre;
    bool spot = m.type == rt::MatType::Spotlight;
    if (spot) {
        double flen = rt::length(m.spot_dir);
        pos = centre - m.spot_dir;
        if (flen > 0)
            note("spotlight: the light stands at the focal point, f behind the emitter, for "
                 "Radiance's d^2/(d+f)^2");
    }
    l << "light_source { " << pvec(pos) << " " << rgb(m.color * power) << "\n    fade_distance "
      << num(fade_) << " fade_power 2";
    if (flat || spot) {
        // The emitter's cosine: a spotlight of tightness 1 along the normal gives cos^1 of the
        // angle. A Radiance spotlight also cuts its output off sharply outside its cone.
        double radius = 89.9, falloff = 90;
        rt::Vec3 aim = normal;
        if (spot) {
            radius = std::min(89.9, m.spot_angle / 2);
            falloff = std::min(90.0, radius + 0.01);
            rt::Vec3 d = rt::normalized(m.spot_dir);
            if (!flat || rt::dot(d, normal) < 0.999) {
                if (flat)
                    note("spotlight aimed off its surface's normal: the emitter cosine is taken "
                         "about the aim");
                aim = d;
            }
        }
        if (spot && flat && radius < 89) {
            // Radiance cuts the spot off by the direction from the emitter; seen from the focal
            // point that cone is wider, so the cut is made by a cone from the emitter that the
            // light must be projected through (a segment from a lit point to the focal point
            // crosses that cone exactly when the point lies inside it).
            double reach = 10 * scene_.cube_size;
            rt::Vec3 d = rt::normalized(aim);
            l << "\n    spotlight point_at " << pvec(pos + aim)
              << " radius 89.9 falloff 90 tightness 1"
              << "\n    projected_through { cone { " << pvec(centre) << ", 0, "
              << pvec(centre + d * reach) << ", " << num(reach * std::tan(radius * rt::kPi / 180))
              << " } }";
        } else {
            l << "\n    spotlight point_at " << pvec(pos + aim) << " radius " << num(radius)
              << " falloff " << num(falloff) << " tightness " << (flat ? 1 : 0);
        }
    }
    if (n1 * n2 > 1) {
        l << "\n    area_light " << pvec(ax1) << ", " << pvec(ax2) << ", " << n1 << ", " << n2;
        if (s.type != rt::SurfType::Polygon) l << " circular";
        if (s.type == rt::SurfType::Sphere) l << " orient";
        l << " area_illumination on";
    }
    if (m.type == rt::MatType::Glow)
        note("glow with maxrad > 0: a light for every point (POV-Ray has no range limit)");
    // The visible emitter, through looks_like (which POV-Ray moves to the light's position and
    // keeps out of shadow tests); no_radiosity because the light already counts it, as Radiance's
    // ambient rays return nothing from a light source.
    bool visible = m.type != rt::MatType::Illum || (m.has_alt && m.alt);
    if (visible) {
        std::string look = m.type == rt::MatType::Illum ? "material { " + material(m.alt) + " }"
                                                        : emitter_texture(m);
        l << "\n    looks_like { " << geometry(s) << " " << look << " translate " << pvec(-pos)
          << " no_radiosity }";
    }
    l << "\n}  // " << rt::mat_type_name(m.type) << " " << rt::surf_type_name(s.type) << " "
      << s.name << ", " << s.loc.str() << "\n";
    body_ << l.str();
}

// A distant source: a parallel light (light, illum, spotlight) and, when it is seen, a sky disc.
void Converter::distant(const rt::Surface& s) {
    const rt::Material& m = *s.mat;
    double half = s.r0 / 2 * rt::kPi / 180;
    double omega = 2 * rt::kPi * (1 - std::cos(half));
    bool lights = m.type != rt::MatType::Glow;
    if (lights) {
        rt::Vec3 mid = scene_.cube_min + rt::Vec3(1, 1, 1) * (scene_.cube_size / 2);
        rt::Vec3 at = mid + s.p0 * (100 * scene_.cube_size);
        body_ << "light_source { " << pvec(at) << " " << rgb(m.color * (omega / rt::kPi))
              << " parallel point_at " << pvec(mid) << " }  // " << rt::mat_type_name(m.type)
              << " source " << s.name << ", " << s.loc.str() << "\n";
        if (s.r0 > 1) note("distant source wider than 1 degree: a parallel light (sharp shadows)");
    }
    bool seen = m.type == rt::MatType::Light || m.type == rt::MatType::Glow ||
                (m.type == rt::MatType::Illum && m.has_alt && m.alt);
    if (seen && m.type != rt::MatType::Illum) {
        // The disc of directions within half the angle of the source's direction, on the sky
        // sphere.
        rt::Vec3 d = to_pov(s.p0);
        // POV-Ray wraps pattern values into [0, 1), so the function gives 0.25 outside the disc
        // and 0.75 inside it, and the colour map switches at 0.5.
        double c = std::cos(std::min(half, rt::kPi));
        sky_layers_ += "  pigment { function { select(" + num(d.x) + " * x + " + num(d.y) +
                       " * y + " + num(d.z) + " * z - " + num(c) +
                       ", 0.25, 0.75) } color_map { [0.5 rgbt <0, 0, 0, 1>] [0.5 " + rgb(m.color) +
                       "] } }  // " + s.name + "\n";
        if (++sky_count_ > 1)
            note("several distant sources seen: their sky discs cover, not add to, each other");
    }
    if (m.type == rt::MatType::Glow)
        note("distant glow: seen on the sky sphere, lights nothing (as Radiance's -ab 0)");
}

void Converter::surface(const rt::Surface& s) {
    if (!s.mat) return;
    const rt::Material& m = *s.mat;
    if (s.type == rt::SurfType::Source) {
        distant(s);
        return;
    }
    bool can_be_source = s.type == rt::SurfType::Polygon || s.type == rt::SurfType::Ring ||
                         s.type == rt::SurfType::Sphere;
    bool is_source =
        can_be_source &&
        (m.type == rt::MatType::Light || m.type == rt::MatType::Spotlight ||
         m.type == rt::MatType::Illum || (m.type == rt::MatType::Glow && m.maxrad > 0));
    if (is_source) {
        light_for(s);
        return;
    }
    if (m.type == rt::MatType::Illum) { // an illum that is not a source: its alternate, or nothing
        if (m.has_alt && m.alt)
            body_ << "object { " << geometry(s) << " material { " << material(m.alt) << " } }  // "
                  << s.name << "\n";
        return;
    }
    if (m.type == rt::MatType::Mirror && m.has_alt && m.alt)
        note("mirror alternate material ignored");
    if (s.type == rt::SurfType::Cylinder && m.is_emitter() && m.type != rt::MatType::Glow)
        note("emitting cylinder: seen, but it lights nothing in POV-Ray (no cylinder-shaped area "
             "light)");
    body_ << "object { " << geometry(s) << " material { " << material(&m) << " } }  // "
          << rt::surf_type_name(s.type) << " " << s.name << ", " << s.loc.str() << "\n";
}

std::string Converter::camera() {
    const rt::View& v = opt_.pic.view;
    std::ostringstream c;
    if (v.vfore > rt::kFtiny || v.vaft > rt::kFtiny)
        throw rt::user_error("fore and aft clipping (-vo, -va) have no POV-Ray counterpart");
    if (v.type == 'v') {
        // Radiance's ray for image point (x, y) in [-.5, .5]: vdir + x hn hvec + y vn vvec, shifted
        // by
        // (-vs, -vl); POV-Ray's: direction + x right + y up, the same with these vectors.
        rt::Vec3 right = v.hvec * v.hn, up = v.vvec * v.vn;
        rt::Vec3 dir = v.dir_unit + right * v.hoff + up * v.voff;
        c << "camera { perspective location " << pvec(v.vp) << "\n  direction " << pvec(dir)
          << " right " << pvec(right) << " up " << pvec(up) << " }\n";
    } else if (v.type == 'l') {
        rt::Vec3 right = v.hvec * v.hn, up = v.vvec * v.vn;
        rt::Vec3 at = v.vp + right * v.hoff + up * v.voff;
        c << "camera { orthographic location " << pvec(at) << "\n  direction " << pvec(v.dir_unit)
          << " right " << pvec(right) << " up " << pvec(up) << " }\n";
    } else {
        throw rt::user_error(
            "view type -vt" + std::string(1, v.type) +
            " has no POV-Ray twin (rad2pov converts perspective -vtv and parallel -vtl views)");
    }
    return c.str();
}

std::string Converter::convert() {
    std::string cam = camera();
    for (const auto& s : scene_.surfaces)
        surface(s);
    for (const auto& in : scene_.instances)
        instance(*in, body_, false);
    int xres = opt_.pic.xres, yres = opt_.pic.yres;
    double pa = opt_.pic.pa;
    rt::normaspect(opt_.pic.view.aspect(), pa, xres, yres);

    std::ostringstream o;
    o << "// POV-Ray 3.7 twin of a Radiance scene, made by: " << opt_.command_line << "\n";
    o << "// Render: povray +I<this file> +W" << xres << " +H" << yres
      << " +FH -A -D +O<picture.hdr> (an HDR picture in Radiance's units, W/sr/m^2)\n";
    o << "// Coordinates: Radiance (x, y, z) -> POV-Ray <x, z, y> (the swap turns right-handed "
         "into left-handed).\n";
    o << "// Lights: fade_distance " << num(fade_)
      << " fade_power 2 makes POV-Ray's falloff 2 D^2/d^2; colours carry "
         "Radiance radiance x area / (2 pi D^2).\n";
    for (auto& n : notes_)
        o << "// Approximation: " << n << "\n";
    o << "#version 3.7;\n";
    o << "global_settings {\n  assumed_gamma 1.0\n  ambient_light " << rgb(opt_.render.av)
      << "\n  max_trace_level " << std::max(1, opt_.render.lr) << "\n  adc_bailout "
      << num(std::max(opt_.render.lw, 1e-10)) << "\n";
    if (opt_.render.ab > 0) {
        // POV-Ray's radiosity stands in for Radiance's ambient calculation: -ab bounces, -ad rays.
        o << "  radiosity { recursion_limit " << std::min(opt_.render.ab, 20) << " count "
          << std::min(std::max(opt_.render.ad, 1), 1600)
          << " error_bound 0.5 nearest_count 10 brightness 1 "
          << "gray_threshold 0 pretrace_start 0.08 pretrace_end 0.01 low_error_factor 0.5 "
             "minimum_reuse 0.005 }\n";
    }
    o << "}\n";
    o << "#default { finish { ambient 0 emission 0 diffuse 0 specular 0 phong 0 } }\n";
    o << cam;
    if (!sky_layers_.empty()) o << "sky_sphere {\n" << sky_layers_ << "}\n";
    o << decl_.str();
    o << body_.str();
    return o.str();
}

} // namespace rad2pov
