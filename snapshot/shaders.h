// shaders.h: GLSL 4.50 sources of the preview: the shaded G-buffer pass (Radiance's plastic, metal,
// trans, glass and light formulas at -ab 0), the shadow-map pass and the background pass.
#pragma once

namespace rt {
namespace snap {
namespace shaders {

// Material kinds and flag bits shared with raster.cpp (Surf.flags.y and Surf.flags.w).
constexpr int kPlastic = 0, kMetal = 1, kTrans = 2, kMirror = 3, kGlass = 4, kDielectric = 5,
              kEmitter = 6;
constexpr int kNoShadow = 1, kPure = 2, kPlanarReflector = 4, kFlat = 8;

inline const char* const kCommon = R"(#version 450 core
const float PI = 3.14159265358979;
const float FTINY = 1e-6;
const int PLASTIC = 0, METAL = 1, TRANS = 2, MIRROR = 3, GLASS = 4, DIELECTRIC = 5, EMITTER = 6;
const int NOSHADOW = 1, PURE = 2, PLANAR = 4, FLAT = 8;
// One surface: material and the exact shape used for per-pixel normals.
struct Surf {
    vec4 color;  // rgb: material colour, or emitted radiance; w: specularity
    vec4 mat;    // x: roughness^2, y: trans, z: tspec, w: index of refraction
    vec4 geo;    // sphere: centre, radius; cone, cylinder: first end, r0; ring: centre, r0
    vec4 geo2;   // cone, cylinder: unit axis, slope (r1 - r0) / length; ring: normal, r1
    vec4 spot;   // spotlight: unit aim (xyz), cos of half the cone angle (w), -2 for none
    ivec4 flags; // x: shape (0 polygon, 1 sphere, 2 cone, 3 ring), y: kind, z: env map or -1, w: bits
    vec4 albedo; // G-buffer albedo (rgb); w: cone length
};
layout(std430, binding = 0) readonly buffer Surfs { Surf surfs[]; };
)";

// Follows kCommon in the fragment stages of curved surfaces (CURVED).
inline const char* const kExactOffset = R"(
// The true curved surface along the ray through mesh point p (unit direction d), in the space
// `model` maps the surface into: the parameter t of the root nearest p, or 1e30 where the ray
// misses (the mesh encloses the surface, so it covers a little more). Solving from p, which lies
// within a fraction of a pixel of the surface, keeps single precision accurate.
float exact_offset(int si, mat4 model, vec3 p, vec3 d) {
    int shape = surfs[si].flags.x;
    vec3 c = (model * vec4(surfs[si].geo.xyz, 1.0)).xyz;
    if (shape == 3) {
        vec3 n = mat3(model) * surfs[si].geo2.xyz;
        float dn = dot(d, n);
        if (dn == 0.0) return 1e30;
        float t = dot(c - p, n) / dn;
        float r = length(p + d * t - c);
        return r >= surfs[si].geo.w && r <= surfs[si].geo2.w ? t : 1e30;
    }
    float A = 1.0, B, C, k = 0.0, h = 0.0, wa = 0.0, da = 0.0, r0 = surfs[si].geo.w;
    vec3 w = p - c;
    if (shape == 1) {
        B = 2.0 * dot(w, d);
        C = dot(w, w) - r0 * r0;
    } else {
        vec3 ax = normalize(mat3(model) * surfs[si].geo2.xyz);
        k = surfs[si].geo2.w;
        h = surfs[si].albedo.w;
        wa = dot(w, ax);
        da = dot(d, ax);
        vec3 wp = w - ax * wa, dp = d - ax * da;
        float r0w = r0 + k * wa;
        A = dot(dp, dp) - k * k * da * da;
        B = 2.0 * (dot(wp, dp) - k * da * r0w);
        C = dot(wp, wp) - r0w * r0w;
    }
    float t1, t2;
    if (abs(A) < 1e-7) {
        if (B == 0.0) return 1e30;
        t1 = t2 = -C / B;
    } else {
        float disc = B * B - 4.0 * A * C;
        if (disc < 0.0) return 1e30;
        float q = -0.5 * (B + (B >= 0.0 ? sqrt(disc) : -sqrt(disc)));
        t1 = q / A;
        t2 = q != 0.0 ? C / q : t1;
    }
    if (shape == 2) {
        // Within the cone's length, and on its own nappe.
        float z1 = wa + t1 * da, z2 = wa + t2 * da;
        bool ok1 = z1 >= 0.0 && z1 <= h && r0 + k * z1 >= 0.0;
        bool ok2 = z2 >= 0.0 && z2 <= h && r0 + k * z2 >= 0.0;
        if (!ok1 && !ok2) return 1e30;
        if (!ok1) return t2;
        if (!ok2) return t1;
    }
    return abs(t1) < abs(t2) ? t1 : t2;
}
)";

// The vertex stage shared by the depth pre-pass and the shading passes: `invariant` makes their
// depths bit-identical, so shading can test GL_EQUAL and run once per pixel. The shadow passes use
// it too (u_casters), so that all passes feed llvmpipe's triangle setup the same vertices.
// Follows kCommon; compiled once for every program.
inline const char* const kMainVertex = R"(
invariant gl_Position;
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in uint a_surf;
uniform mat4 u_proj;   // clip space from eye-relative position
uniform mat4 u_model;  // mirror passes: reflection about the mirror plane
uniform vec4 u_clip0;  // keep dot(xyz, position) + w >= 0 (mirror passes: the viewer's side)
uniform vec4 u_clip1;  // same in raster space (the aft clipping plane)
uniform int u_exclude; // a surface left out (a mirror in its own image): clipped away whole
uniform int u_casters; // shadow passes: surfaces that let shadow rays through are clipped too
out vec3 v_pos;
out vec3 v_rpos;
out vec3 v_nrm;
flat out uint v_surf;
out float gl_ClipDistance[2];
#ifdef INSTANCED
// Instances and meshes: a file's vertices (about its centre) drawn once per placement, insts[0]
// being the scene's own geometry. row: the transform to eye-relative space (a similarity, so its
// linear part also turns normals, up to a scale the fragment stages normalise away); misc.x:
// the placement's first shading record, misc.y: its first G-buffer id.
struct Inst { vec4 row[3]; ivec4 misc; };
layout(std430, binding = 5) readonly buffer Insts { Inst insts[]; };
uniform int u_inst; // the draw's first placement
flat out uint v_id;
#endif
void main() {
#ifdef INSTANCED
    Inst I = insts[u_inst + gl_InstanceID];
    vec4 a = vec4(a_pos, 1.0);
    vec3 pos = vec3(dot(I.row[0], a), dot(I.row[1], a), dot(I.row[2], a));
    v_nrm = vec3(dot(I.row[0].xyz, a_nrm), dot(I.row[1].xyz, a_nrm), dot(I.row[2].xyz, a_nrm));
    int si = I.misc.x + int(a_surf);
    v_id = uint(I.misc.y) + a_surf;
#else
    vec3 pos = a_pos;
    v_nrm = a_nrm;
    int si = int(a_surf);
#endif
    v_pos = pos;
    v_surf = uint(si);
    vec4 r = u_model * vec4(pos, 1.0);
    v_rpos = r.xyz;
    gl_ClipDistance[0] = si == u_exclude || (u_casters != 0 && (surfs[si].flags.w & NOSHADOW) != 0)
                             ? -1.0
                             : dot(u_clip0.xyz, pos) + u_clip0.w;
    gl_ClipDistance[1] = dot(u_clip1.xyz, r.xyz) + u_clip1.w;
    gl_Position = u_proj * r;
}
)";

// What every fragment stage of the depth and shading passes shares: the inputs, the spherical
// -vo/-va clip of fisheye cube faces (RADIAL), and for curved surfaces (CURVED) the exact point
// and depth of the true surface. Only those variants discard or write depth: a shader that may
// loses llvmpipe's early depth test.
inline const char* const kFragmentCommon = R"(
uniform vec2 u_radial_clip;
uniform mat4 u_model;
uniform vec3 u_cam;        // camera position in raster space
uniform vec3 u_fwd;        // camera direction
uniform int u_cam_parallel;
uniform float u_near, u_far;
uniform float u_depth_scale; // shading passes of curved surfaces: 1 + 1e-6, to pass GL_GEQUAL
in vec3 v_pos;
in vec3 v_rpos;
in vec3 v_nrm;
flat in uint v_surf;
#ifdef INSTANCED
flat in uint v_id; // the G-buffer id (else v_surf + 1)
#endif
vec3 g_pos; // the shaded point (eye-relative, unreflected)
void fragment_point() {
#ifdef RADIAL
    if (u_radial_clip.x > 0.0 && length(v_pos) < u_radial_clip.x) discard;
    if (u_radial_clip.y > 0.0 && length(v_pos) > u_radial_clip.y) discard;
#endif
#ifdef CURVED
    vec3 d = u_cam_parallel != 0 ? u_fwd : normalize(v_rpos - u_cam);
    float t = exact_offset(int(v_surf), u_model, v_rpos, d);
    if (t > 1e29) discard;
    vec3 pr = v_rpos + d * t;
    float dist = dot(pr - u_cam, u_fwd);
    if (dist <= 0.0) discard;
    float z = u_cam_parallel != 0 ? (u_far - dist) / (u_far - u_near) : u_near / dist;
    gl_FragDepth = clamp(z * u_depth_scale, 0.0, 1.0);
    g_pos = (u_model * vec4(pr, 1.0)).xyz; // reflections are their own inverse
#else
    g_pos = v_pos;
#endif
}
)";

// The sink reads what the shading pass reads, component for component, and goes to no draw
// buffer: llvmpipe keys its triangle-setup code (compiled anew in every process, unlike shaders,
// which Mesa's cache keeps) on the fragment inputs, so both passes then share one.
inline const char* const kDepthFragment = R"(
layout(location = 0) out vec4 o_sink;
void main() {
    fragment_point();
#ifdef CURVED
    o_sink = vec4(v_rpos + v_nrm, float(v_surf));
#else
    o_sink = vec4(v_pos + v_nrm, float(v_surf));
#endif
#ifdef INSTANCED
    o_sink.w += float(v_id);
#endif
}
)";

// The shading pass; compiled once as is and once with TRANSPARENT defined (dual-source blending:
// the first output adds light, the second multiplies what lies behind).
inline const char* const kMainFragment = R"(
// pos.w: kind (0 flat point, 1 sphere, 2 cylinder, 3 distant, 4 convex polygon v[0..extra.y))
struct Piece { vec4 pos; vec4 axis; vec4 extra; vec4 v[4]; };
layout(std430, binding = 1) readonly buffer Pieces { Piece pieces[]; };
struct LightG {
    vec4 rad;    // rgb radiance, w: glow maxrad (0 = unlimited)
    vec4 centre; // point: shadow centre (xyz), far (w); distant: direction
    vec4 spot;   // unit aim, cos half angle (-2 = not a spot)
    vec4 misc;   // x: focal length, y: shadow layer (-1 none), z: distant
    ivec4 range; // x: first piece, y: pieces, z: first cascade, w: cascades (distant)
};
layout(std430, binding = 2) readonly buffer Lights { LightG lights[]; };
// One orthographic shadow map of a distant source: eye-relative position to (u, v, depth / far).
struct Cascade { mat4 m; vec4 p; }; // p.x: layer, p.y: texel size
layout(std430, binding = 4) readonly buffer Cascades { Cascade cascades[]; };
uniform int u_nlights;
layout(binding = 0) uniform samplerCubeArrayShadow u_cube_shadow;
layout(binding = 1) uniform sampler2DArrayShadow u_dir_shadow;
layout(binding = 2) uniform samplerCubeArray u_env;
uniform vec3 u_eye;       // where view rays start (mirror passes: the mirrored eye)
uniform int u_parallel;   // parallel view: every ray along u_vdir
uniform vec3 u_vdir;      // view direction (unit)
uniform float u_vfore;
uniform int u_zmode;      // 0: perspective, 1: parallel, 2: radial (cube faces)
uniform vec3 u_ambient;
uniform float u_cube_res;
uniform int u_use_env;
layout(location = 0) out vec4 o_color;
#ifdef TRANSPARENT
layout(location = 0, index = 1) out vec4 o_trans;
#else
layout(location = 1) out vec4 o_nz;
layout(location = 2) out vec4 o_aid;
layout(location = 3) out vec4 o_refl;
#endif

// Radiance's Fresnel approximation (FRESNE in ray.h).
float fresne(float ci) { return exp(-5.85 * ci) - 0.00287735; }

#ifdef HAS_POLYGON_SOURCES
// atan2(y, x) for y >= 0, to 1e-5 radians (a minimax polynomial; llvmpipe's atan is slow).
float atan2_pos(float y, float x) {
    float ax = abs(x);
    float a = min(ax, y) / max(max(ax, y), 1e-30);
    float s = a * a;
    float r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
    if (y > ax) r = 1.57079637 - r;
    if (x < 0.0) r = 3.14159274 - r;
    return r;
}
// An edge's term of Lambert's formula: the angle it subtends times the cosine of its plane's
// normal with n. Both are independent of the lengths of a and b, so they need no normalising.
float edge_term(vec3 a, vec3 b, vec3 n) {
    vec3 cr = cross(a, b);
    float l2 = dot(cr, cr);
    float l = sqrt(l2);
    return l2 > 1e-24 * dot(a, a) * dot(b, b) ? atan2_pos(l, dot(a, b)) * dot(cr, n) / l : 0.0;
}
// The edge a-b clipped to the hemisphere (h: heights above it). One edge_term for the three
// cases: llvmpipe runs every side of a branch under lane masks, so three calls cost three.
void clipped_edge(vec3 a, vec3 b, float ha, float hb, vec3 n, inout float sum, inout vec3 exitp, inout vec3 entryp) {
    bool ina = ha >= 0.0, inb = hb >= 0.0;
    vec3 x = a + (b - a) * (ha / (ha - hb)); // where it crosses the horizon, when it does
    if (ina && !inb) exitp = x;
    if (inb && !ina) entryp = x;
    float t = edge_term(ina ? a : x, inb ? b : x, n);
    if (ina || inb) sum += t;
}
// Lambert's formula: the cosine-weighted solid angle of a convex polygon (3 or 4 corners of
// piece pi; a triangle repeats its first corner) seen from q on a surface with normal n, after
// clipping it to the hemisphere above the surface. The diffuse light of a polygon source is then
// exact at any distance. Written without local arrays: llvmpipe keeps dynamically indexed ones
// in memory, per pixel.
float projected_solid_angle(int pi, vec3 q, vec3 n) {
    vec3 v0 = pieces[pi].v[0].xyz - q, v1 = pieces[pi].v[1].xyz - q;
    vec3 v2 = pieces[pi].v[2].xyz - q, v3 = pieces[pi].v[3].xyz - q;
    float h0 = dot(v0, n), h1 = dot(v1, n), h2 = dot(v2, n), h3 = dot(v3, n);
    if (max(max(h0, h1), max(h2, h3)) < 0.0) return 0.0;
    float sum = 0.0;
    vec3 exitp = vec3(0.0), entryp = vec3(0.0);
    clipped_edge(v0, v1, h0, h1, n, sum, exitp, entryp);
    clipped_edge(v1, v2, h1, h2, n, sum, exitp, entryp);
    clipped_edge(v2, v3, h2, h3, n, sum, exitp, entryp);
    clipped_edge(v3, v0, h3, h0, n, sum, exitp, entryp);
    if (min(min(h0, h1), min(h2, h3)) < 0.0) sum += edge_term(exitp, entryp, n); // along the horizon
    return 0.5 * abs(sum);
}
#endif

float visibility(int li, vec3 Q, vec3 nl) {
    int layer = int(lights[li].misc.y);
    if (layer < 0) return 1.0;
#ifdef HAS_DISTANT_SOURCES
    if (lights[li].misc.z > 0.5) {
        // Distant: the finest cascade whose box holds the point (the last one holds the scene).
        int first = lights[li].range.z, count = lights[li].range.w;
        for (int c = first; c < first + count; ++c) {
            vec4 s = cascades[c].m * vec4(Q + nl * (1.5 * cascades[c].p.y), 1.0);
            if (all(greaterThan(s.xy, vec2(0.002))) && all(lessThan(s.xy, vec2(0.998))) && s.z <= 1.0)
                return texture(u_dir_shadow, vec4(s.xy, cascades[c].p.x, s.z - 2e-5));
        }
        return 1.0;
    }
#endif
    // Normal offset by a texel and a half (texel size grows with distance from the light).
    vec3 d = Q - lights[li].centre.xyz;
    d += nl * (3.0 * length(d) / u_cube_res);
    return texture(u_cube_shadow, vec4(d, float(layer)), length(d) / lights[li].centre.w - 2e-5);
}

// The shading normal at Q: exact for spheres (shape 1) and cones and cylinders (shape 2), the
// interpolated one elsewhere.
vec3 surface_normal(Surf s, vec3 Q) {
#ifdef CURVED
    int shape = s.flags.x;
    if (shape == 1) {
        return normalize(Q - s.geo.xyz);
    } else if (shape == 2) {
        vec3 d = Q - s.geo.xyz;
        vec3 ax = s.geo2.xyz;
        vec3 rad = d - ax * dot(d, ax);
        float rl = length(rad);
        return rl > 0.0 ? normalize(rad / rl - ax * s.geo2.w) : normalize(v_nrm);
    }
    return normalize(v_nrm);
#else
    return normalize(v_nrm); // polygons only (is_curved)
#endif
}

// The distance stored with the G-buffer: along the ray from the view's fore clipping plane.
float view_depth(vec3 Q) {
    if (u_zmode == 0) {
        float dd = length(Q);
        return dd - u_vfore * dd / dot(Q, u_vdir);
    } else if (u_zmode == 1) {
        return dot(Q, u_vdir) - u_vfore;
    }
    return length(Q) - u_vfore;
}

#ifdef HAS_GLASS
// Radiance's m_glass: a thin pane with two interfaces and internal reflections.
void glass(Surf s, float pdot, out vec3 tfac, out vec3 refl) {
    float ri = s.mat.w;
    float cos2 = sqrt((1.0 - 1.0 / (ri * ri)) + pdot * pdot / (ri * ri));
    vec3 mc = pow(max(s.color.rgb, vec3(0.0)), vec3(1.0 / cos2));
    float r1e = (pdot - ri * cos2) / (pdot + ri * cos2); r1e *= r1e;
    float r1m = (1.0 / pdot - ri / cos2) / (1.0 / pdot + ri / cos2); r1m *= r1m;
    tfac = 0.5 * (1.0 - r1e) * (1.0 - r1e) * mc / (1.0 - r1e * r1e * mc * mc) +
           0.5 * (1.0 - r1m) * (1.0 - r1m) * mc / (1.0 - r1m * r1m * mc * mc);
    vec3 m2 = mc * mc;
    refl = 0.5 * r1e * (1.0 + (1.0 - 2.0 * r1e) * m2) / (1.0 - r1e * r1e * m2) +
           0.5 * r1m * (1.0 + (1.0 - 2.0 * r1m) * m2) / (1.0 - r1m * r1m * m2);
}

// Dielectric and interface seen straight through (no refraction in a preview), less the two
// Fresnel reflections.
void dielectric(Surf s, float pdot, out vec3 tfac, out vec3 refl) {
    float r0 = (s.mat.w - 1.0) / (s.mat.w + 1.0); r0 *= r0;
    float f = r0 + (1.0 - r0) * pow(1.0 - pdot, 5.0);
    tfac = s.color.rgb * (1.0 - f) * (1.0 - f);
    refl = vec3(f);
}
#endif

// What Radiance's m_normal knows of a surface point: colours and the shares of diffuse and
// specular reflection and transmission.
struct Normal {
    vec3 mcolor, scolor;
    float rspec, alpha2, trans, tspec, rdiff, tdiff;
    bool pure, flat_;
};

Normal normal_material(Surf s, int kind, float rod) {
    Normal m;
    m.mcolor = s.color.rgb;
    m.rspec = s.color.w;
    m.alpha2 = s.mat.x;
    m.pure = (s.flags.w & PURE) != 0;
    float fest = 0.0;
#ifdef HAS_PURE_SPECULAR
    if (m.pure && m.rspec >= FTINY) {
        fest = fresne(rod < 0.0 ? -rod : rod);
        m.rspec += fest * (1.0 - m.rspec);
    }
#endif
    m.trans = 0.0; m.tspec = 0.0; m.tdiff = 0.0;
#ifdef HAS_TRANS
    if (kind == TRANS) {
        m.trans = s.mat.y * (1.0 - m.rspec);
        m.tspec = m.trans * s.mat.z;
        m.tdiff = m.trans - m.tspec;
    }
#endif
    m.rdiff = 1.0 - m.trans - m.rspec;
    if (kind == MIRROR) { m.rdiff = 0.0; m.tdiff = 0.0; m.rspec = 1.0; }
    if (kind == MIRROR) m.scolor = m.mcolor;
    else if (kind != METAL) m.scolor = vec3(m.rspec);
    else if (fest > FTINY) m.scolor = fest + m.mcolor * (m.rspec * (1.0 - fest));
    else m.scolor = m.mcolor * m.rspec;
    m.flat_ = (s.flags.w & FLAT) != 0;
    return m;
}

// Adds to lsum the light of source piece pi reflected or transmitted at Q toward the viewer.
void add_piece_light(inout vec3 lsum, Normal m, int pi, vec3 Q, vec3 nf, vec3 rdir, vec4 lrad,
                     vec4 lspot, float flen) {
    vec4 ppos = pieces[pi].pos, paxis = pieces[pi].axis;
    int pk = int(ppos.w);
    vec3 ldir;
    float omega;
#ifdef HAS_DISTANT_SOURCES
    if (pk == 3) {
        ldir = ppos.xyz;
        omega = paxis.w;
    } else
#endif
    {
        vec3 d = ppos.xyz - Q;
        float d2 = dot(d, d);
        float dist = sqrt(d2);
        ldir = d / dist;
        if (pk == 0 || pk == 4) {
            float cs = -dot(paxis.xyz, ldir);
            if (cs <= 0.0) return;
            omega = paxis.w * cs / d2;
#ifdef HAS_ROUND_SOURCES
        } else if (pk == 1) {
            float x = paxis.w * paxis.w / d2;
            omega = x >= 1.0 ? 2.0 * PI : 2.0 * PI * x / (1.0 + sqrt(1.0 - x));
        } else {
            float ca = dot(ldir, paxis.xyz);
            omega = 2.0 * paxis.w * pieces[pi].extra.x * sqrt(max(0.0, 1.0 - ca * ca)) / d2;
#endif
        }
        omega = min(omega, 2.0 * PI);
        if (lrad.w > 0.0 && dist > lrad.w) return;
#ifdef HAS_SPOTLIGHTS
        if (lspot.w > -1.5) {
            if (dot(-ldir, lspot.xyz) < lspot.w) return;
            omega *= d2 / ((dist + flen) * (dist + flen));
        }
#endif
    }
    float ldot = dot(nf, ldir);
    // Wrong side (a triangle is clipped to the right side below instead).
    if (pk != 4 && (ldot < 0.0 ? m.trans <= FTINY : m.trans >= 1.0 - FTINY)) return;
    float lrdiff = m.rdiff, ltdiff = m.tdiff;
#ifdef HAS_PURE_SPECULAR
    if (m.pure && m.rspec >= FTINY && (lrdiff >= FTINY || ltdiff >= FTINY)) {
        float f = 1.0 - fresne(abs(ldot));
        lrdiff *= f;
        ltdiff *= f;
    }
#endif
#ifdef HAS_POLYGON_SOURCES
    if (pk == 4 && dot(ppos.xyz - Q, ppos.xyz - Q) < pieces[pi].extra.z) {
        // Near the piece (within 4 times its size) its point value is off: the diffuse light
        // exactly, reflected on the front, transmitted from the back.
        if (lrdiff > FTINY)
            lsum += m.mcolor * (lrdiff / PI * projected_solid_angle(pi, Q, nf));
#ifdef HAS_TRANS
        // Only trans transmits diffusely (llvmpipe would run this on every pixel).
        if (ltdiff > FTINY)
            lsum += m.mcolor * (ltdiff / PI * projected_solid_angle(pi, Q, -nf));
#endif
    } else
#endif
    {
        if (ldot > FTINY && lrdiff > FTINY) lsum += m.mcolor * (ldot * omega * lrdiff / PI);
        if (ldot < -FTINY && ltdiff > FTINY) lsum += m.mcolor * (-ldot * omega * ltdiff / PI);
    }
#ifdef HAS_ROUGH_SPECULAR
    if (ldot > FTINY && !m.pure && m.rspec > FTINY) {
        // Ward's Gaussian lobe as Radiance 5+ evaluates it (the W-G-M-D model).
        float a2 = m.alpha2 + (m.flat_ ? omega * (0.25 / PI) : 0.0);
        vec3 h = ldir - rdir;
        float d2 = dot(h, nf);
        d2 *= d2;
        float d3 = dot(h, h);
        float d4 = (d3 - d2) / d2;
        float g = exp(-d4 / a2) * d3 / (PI * d2 * d2 * a2);
        if (g > FTINY) lsum += m.scolor * (g * ldot * omega);
    }
#endif
}

// Radiance's m_normal (plastic, metal, trans, and mirror's reflection) with direct light from
// every source piece; refl gets the weight of a planar mirror image, tfac what shows through.
vec3 shade_normal(Surf s, int kind, vec3 Q, vec3 nf, vec3 rdir, float rod, inout vec3 refl,
                  inout vec3 tfac) {
    Normal m = normal_material(s, kind, rod);
    vec3 col = vec3(0.0);
    // -ab 0: the ambient value stands in for all indirect light, diffuse and rough specular.
    vec3 amb = m.mcolor * (m.rdiff + m.tdiff);
    if (!m.pure && m.rspec > FTINY) amb += m.scolor;
    col += amb * u_ambient;
#ifdef HAS_PURE_SPECULAR
    if (m.pure && m.rspec > FTINY) {
        if ((s.flags.w & PLANAR) != 0) refl = m.scolor;
        else if (u_use_env != 0 && s.flags.z >= 0)
            col += m.scolor * texture(u_env, vec4(reflect(rdir, nf), float(s.flags.z))).rgb;
        else col += m.scolor * u_ambient;
    }
#endif
    for (int li = 0; li < u_nlights; ++li) {
        // Once per source, in uniform control flow (llvmpipe runs both sides of a branch that
        // differs between the pixels of a SIMD group): whether the point sees it.
        vec3 lc = lights[li].misc.z > 0.5 ? lights[li].centre.xyz : lights[li].centre.xyz - Q;
        float vis = visibility(li, Q, (m.trans > FTINY && dot(nf, lc) < 0.0) ? -nf : nf);
        if (vis <= 0.0) continue;
        vec4 lrad = lights[li].rad, lspot = lights[li].spot;
        float flen = lights[li].misc.x;
        int first = lights[li].range.x, count = lights[li].range.y;
        vec3 lsum = vec3(0.0);
        for (int pi = first; pi < first + count; ++pi)
            add_piece_light(lsum, m, pi, Q, nf, rdir, lrad, lspot, flen);
        col += lsum * lrad.rgb * vis;
    }
    if (kind == TRANS) tfac = m.mcolor * m.tspec;
    return col;
}

void main() {
    fragment_point();
    int si = int(v_surf);
    vec3 Q = g_pos;
    Surf s = surfs[si];
    vec3 rdir = u_parallel != 0 ? u_vdir : normalize(Q - u_eye);
    vec3 n = surface_normal(s, Q);
    if ((s.flags.w & FLAT) == 0 && dot(n, v_nrm) < 0.0) n = -n; // inward surfaces
    float rod = -dot(rdir, n);
    vec3 nf = rod < 0.0 ? -n : n;
    float pdot = max(abs(rod), 0.001);
    int kind = s.flags.y;
    float z = view_depth(Q);
    vec3 col = vec3(0.0);
    vec3 tfac = vec3(0.0);
    vec3 refl = vec3(0.0); // weight of the planar mirror image added later
    if (kind == EMITTER) {
        // Radiance's m_light: black from behind, and outside a spotlight's cone.
        col = rod > 0.0 ? s.color.rgb : vec3(0.0);
#ifdef HAS_SPOTLIGHTS
        if (s.spot.w > -1.5 && dot(-rdir, s.spot.xyz) < s.spot.w) col = vec3(0.0);
#endif
#ifdef HAS_GLASS
    } else if (kind == GLASS) {
        glass(s, pdot, tfac, refl);
    } else if (kind == DIELECTRIC) {
        dielectric(s, pdot, tfac, refl);
#endif
    } else {
        col = shade_normal(s, kind, Q, nf, rdir, rod, refl, tfac);
    }
    o_color = vec4(col, 1.0);
#ifdef TRANSPARENT
    o_trans = vec4(tfac, 1.0);
#else
    o_nz = vec4(nf, z);
#ifdef INSTANCED
    o_aid = vec4(s.albedo.rgb, float(v_id));
#else
    o_aid = vec4(s.albedo.rgb, float(si + 1));
#endif
    o_refl = vec4(refl, 0.0);
#endif
}
)";

// Shadow maps hold distance / far: radial from a point light, along the direction of a distant one.
// Drawn with kMainVertex (u_model the identity, so v_rpos is v_pos); the sink, as in the depth
// pass, reads what the shading pass reads and goes to no draw buffer.
inline const char* const kShadowFragment = R"(
uniform vec3 u_centre;
uniform vec3 u_dir;
uniform float u_far;
uniform int u_mode; // 0: radial, 1: along u_dir
in vec3 v_pos;
in vec3 v_rpos;
in vec3 v_nrm;
flat in uint v_surf;
#ifdef INSTANCED
flat in uint v_id;
#endif
layout(location = 0) out vec4 o_sink;
void main() {
#ifdef CURVED
    vec3 p = v_rpos;
    vec3 d = u_mode == 0 ? normalize(p - u_centre) : u_dir;
    float t = exact_offset(int(v_surf), mat4(1.0), p, d);
    if (t > 1e29) discard;
    p += d * t;
#else
    vec3 p = v_pos;
#endif
    float dd = u_mode == 0 ? length(p - u_centre) : dot(p - u_centre, u_dir);
    gl_FragDepth = clamp(dd / u_far, 0.0, 1.0);
#ifdef CURVED
    o_sink = vec4(v_nrm, float(v_surf));
#ifdef RADIAL
    o_sink.xyz += v_pos;
#endif
#else
    o_sink = vec4(v_nrm, float(v_surf));
#endif
#ifdef INSTANCED
    o_sink.w += float(v_id);
#endif
}
)";

inline const char* const kBackgroundVertex = R"(#version 450 core
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

// Where no surface was drawn: the distant sources the ray points into, as Radiance's sourcehit
// (the smallest source containing the ray wins, so the sun shows in front of the sky), else
// nothing (black, id 0, depth 1e10).
inline const char* const kBackgroundFragment = R"(#version 450 core
struct Bg { vec4 dir; vec4 rad; }; // dir: unit (xyz), cos half angle (w); rad: rgb, surface (w)
layout(std430, binding = 3) readonly buffer Bgs { Bg bgs[]; };
uniform int u_nbg;
uniform vec2 u_size;
uniform vec3 u_h, u_v, u_d;
uniform float u_hn, u_vn, u_hoff, u_voff;
uniform int u_parallel;
uniform vec4 u_mirror; // xyz: plane normal to reflect rays about; w: 1 when on
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_nz;
layout(location = 2) out vec4 o_aid;
layout(location = 3) out vec4 o_refl;
void main() {
    vec2 xy = gl_FragCoord.xy / u_size;
    vec3 d = u_d;
    if (u_parallel == 0)
        d = normalize(u_d + u_h * ((xy.x + u_hoff - 0.5) * u_hn) + u_v * ((xy.y + u_voff - 0.5) * u_vn));
    if (u_mirror.w > 0.5) d = reflect(d, u_mirror.xyz);
    int best = -1;
    float bestcos = -2.0;
    for (int i = 0; i < u_nbg; ++i) {
        if (dot(d, bgs[i].dir.xyz) >= bgs[i].dir.w && bgs[i].dir.w > bestcos) {
            best = i;
            bestcos = bgs[i].dir.w;
        }
    }
    o_color = vec4(best < 0 ? vec3(0.0) : bgs[best].rad.rgb, 1.0);
    o_nz = vec4(0.0, 0.0, 0.0, 1e10);
    o_aid = vec4(0.0, 0.0, 0.0, best < 0 ? 0.0 : bgs[best].rad.w + 1.0);
    o_refl = vec4(0.0);
}
)";

} // namespace shaders
} // namespace snap
} // namespace rt
