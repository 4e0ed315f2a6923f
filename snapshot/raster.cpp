// raster.cpp: draws the preview with OpenGL 4.5: one shaded pass into a floating-point G-buffer,
// shadow maps per source, planar mirrors by a reflected pass, cube environment maps.
#include "snapshot/raster.h"

#include "rtrace_core/error.h"
#include "snapshot/gl_context.h"
#include "snapshot/shaders.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

namespace rt {
namespace snap {

bool is_transparent(const Surface& s) {
    const Material* m = s.mat;
    if (m->type == MatType::Illum && m->alt) m = m->alt;
    switch (m->type) {
    case MatType::Glass:
    case MatType::Dielectric:
    case MatType::Interface:
        return true;
    case MatType::Trans:
        return m->trans * m->tspec > kFtiny;
    default:
        return false;
    }
}

namespace {

using Mat4 = std::array<double, 16>; // row-major

Mat4 identity() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Mat4 mul(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[4 * i + k] * b[4 * k + j];
            r[4 * i + j] = s;
        }
    return r;
}

void upload(GLint loc, const Mat4& m) {
    float f[16];
    for (int i = 0; i < 16; ++i)
        f[i] = static_cast<float>(m[i]);
    glUniformMatrix4fv(loc, 1, GL_TRUE, f);
}

// A camera over eye-relative coordinates: clip = proj * (q - pos), for a perspective or parallel
// Radiance view (hvec, vvec, dir, hn, vn, hoff, voff exactly as View::ray uses them).
struct Camera {
    Mat4 m;
    View v;
    Vec3 pos; // eye-relative camera position
    int w = 0, h = 0;
};

// Perspective with reversed depth and an infinite far plane (clip z = near, w = distance along
// dir): window x of a point is then exactly View::ray's inverse, (i + 0.5) / w at pixel centres.
Camera make_camera(const View& v, const Vec3& pos, int w, int h, double near, double far) {
    Camera c;
    c.v = v;
    c.pos = pos;
    c.w = w;
    c.h = h;
    Mat4 rot = {v.hvec.x,      v.hvec.y,      v.hvec.z,      0, v.vvec.x, v.vvec.y, v.vvec.z, 0,
                -v.dir_unit.x, -v.dir_unit.y, -v.dir_unit.z, 0, 0,        0,        0,        1};
    Mat4 tr = identity();
    tr[3] = -pos.x;
    tr[7] = -pos.y;
    tr[11] = -pos.z;
    Mat4 proj{};
    if (v.type == 'l') {
        proj = {2 / v.hn,
                0,
                0,
                -2 * v.hoff,
                0,
                2 / v.vn,
                0,
                -2 * v.voff,
                0,
                0,
                1 / (far - near),
                far / (far - near),
                0,
                0,
                0,
                1};
    } else {
        proj = {2 / v.hn, 0, 2 * v.hoff, 0, 0, 2 / v.vn, 2 * v.voff, 0, 0, 0, 0, near, 0, 0, -1, 0};
    }
    c.m = mul(proj, mul(rot, tr));
    return c;
}

View face_view(int f) {
    // GL's cube map faces: +X -X +Y -Y +Z -Z with the up vectors that make the rendered image
    // the face as the sampler reads it.
    static const double dirs[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    static const double ups[6][3] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1},
                                     {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
    View v;
    v.type = 'v';
    v.vdir = {dirs[f][0], dirs[f][1], dirs[f][2]};
    v.vup = {ups[f][0], ups[f][1], ups[f][2]};
    v.horiz = v.vert = 90;
    v.setup();
    return v;
}

struct Prog {
    GLuint id = 0;
    std::map<std::string, GLint> locs;
    GLint operator[](const char* name) {
        auto it = locs.find(name);
        if (it != locs.end()) return it->second;
        GLint l = glGetUniformLocation(id, name);
        locs[name] = l;
        return l;
    }
};

// std430 layouts of the shader structs (all vec4-aligned).
struct SurfGpu {
    float color[4], mat[4], geo[4], geo2[4], spot[4];
    int32_t flags[4];
    float albedo[4];
};
struct PieceGpu {
    float pos[4], axis[4], extra[4], v[4][4];
};
struct LightGpu {
    float rad[4], centre[4], spot[4], misc[4];
    int32_t range[4];
};
struct BgGpu {
    float dir[4], rad[4];
};

void set4(float* d, double a, double b, double c, double e) {
    d[0] = static_cast<float>(a);
    d[1] = static_cast<float>(b);
    d[2] = static_cast<float>(c);
    d[3] = static_cast<float>(e);
}

const Material& shading_material(const Surface& s) {
    const Material* m = s.mat;
    if ((m->type == MatType::Illum || m->type == MatType::Mirror) && m->has_alt && m->alt)
        m = m->alt;
    return *m;
}

bool pure_specular(const Material& m) {
    switch (m.type) {
    case MatType::Mirror:
        return true;
    case MatType::Plastic:
    case MatType::Metal:
    case MatType::Trans:
        return m.spec > kFtiny && m.rough * m.rough <= kFtiny;
    default:
        return false;
    }
}

} // namespace

struct Renderer::Impl {
    const Scene& scene;
    const LightSet& lightset;
    View view;
    int xres, yres;
    RenderOptions opt;
    RenderStats& stats;
    Vec3 vp; // world position of the eye-relative origin

    Mesh mesh;
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLuint ssbo[5] = {0, 0, 0, 0, 0};
    // [0]: polygons (fixed-function depth), [1]: curved surfaces (exact depth per pixel).
    Prog depth[2], main[2], trans[2], shadow[2], bg;
    GLuint cube_shadow = 0, dir_shadow = 0, env = 0;
    int cube_res = 1;
    std::vector<LightGpu> light_gpu;
    std::vector<int> env_surfaces;      // surface of each environment map layer
    std::vector<int> planar_reflectors; // surfaces
    std::vector<SurfGpu> surf_gpu;
    double scene_far = 1;    // farthest scene point from the eye
    Vec3 scene_lo, scene_hi; // eye-relative bounds

    // Frame buffers: the G-buffer target, the mirror target, the cube-face targets.
    GLuint fbo = 0, rb[5] = {0, 0, 0, 0, 0};
    // Colour attachments of the G-buffer target: colour, normal + depth, albedo + id, and the
    // weight of the planar mirror images only when the scene has planar reflectors.
    int gbuffer_attachments() const { return planar_reflectors.empty() ? 3 : 4; }
    int fbo_w = 0, fbo_h = 0;
    GLuint mfbo = 0, mrb[2] = {0, 0};
    int mfbo_w = 0, mfbo_h = 0;
    GLuint sfbo = 0, efbo = 0, erb = 0;

    Impl(const Scene& s, const LightSet& l, const View& v, int x, int y, const RenderOptions& o,
         RenderStats& st)
        : scene(s), lightset(l), view(v), xres(x), yres(y), opt(o), stats(st), vp(v.vp) {}

    ~Impl() {
        GLuint rbs[] = {rb[0], rb[1], rb[2], rb[3], rb[4], mrb[0], mrb[1], erb};
        glDeleteRenderbuffers(8, rbs);
        GLuint fbos[] = {fbo, mfbo, sfbo, efbo};
        glDeleteFramebuffers(4, fbos);
        GLuint tex[] = {cube_shadow, dir_shadow, env};
        glDeleteTextures(3, tex);
        glDeleteBuffers(5, ssbo);
        GLuint bufs[] = {vbo, ebo};
        glDeleteBuffers(2, bufs);
        glDeleteVertexArrays(1, &vao);
        for (int k = 0; k < 2; ++k)
            for (GLuint p : {depth[k].id, main[k].id, trans[k].id, shadow[k].id})
                if (p) glDeleteProgram(p);
        if (bg.id) glDeleteProgram(bg.id);
    }

    void build() {
        // Scene bounds (eye-relative) and how far the scene reaches from the eye.
        scene_lo = scene.cube_min - vp;
        scene_hi = scene_lo + Vec3(scene.cube_size, scene.cube_size, scene.cube_size);
        scene_far = 0;
        for (int i = 0; i < 8; ++i) {
            Vec3 c((i & 1) ? scene_hi.x : scene_lo.x, (i & 2) ? scene_hi.y : scene_lo.y,
                   (i & 4) ? scene_hi.z : scene_lo.z);
            scene_far = std::max(scene_far, length(c));
        }
        TessOptions to;
        to.origin = vp;
        to.eye = vp;
        to.tolerance_px = opt.tolerance_px;
        if (view.type == 'v' || view.type == 'l') {
            to.parallel = view.type == 'l';
            to.px_per_unit = std::max(xres / view.hn, yres / view.vn);
        } else {
            to.px_per_unit = face_resolution() / 2.0;
        }
        mesh = tessellate_scene(
            scene, to, [](const Surface& s) { return visible_to_view(s); },
            [](const Surface& s) { return is_transparent(s); });
        stats.triangles = mesh.index.size() / 3;

        gl_clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
        glGenVertexArrays(1, &vao);
        glBindVertexArray(vao);
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, mesh.verts.size() * sizeof(MeshVertex), mesh.verts.data(),
                     GL_STATIC_DRAW);
        glGenBuffers(1, &ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.index.size() * sizeof(uint32_t),
                     mesh.index.data(), GL_STATIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                              reinterpret_cast<void*>(offsetof(MeshVertex, p)));
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                              reinterpret_cast<void*>(offsetof(MeshVertex, n)));
        glEnableVertexAttribArray(2);
        glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(MeshVertex),
                               reinterpret_cast<void*>(offsetof(MeshVertex, surf)));

        build_surfaces();
        build_lights();
        glGenBuffers(5, ssbo);
        upload_ssbo(0, surf_gpu.data(), surf_gpu.size() * sizeof(SurfGpu));
        std::vector<PieceGpu> pg;
        for (auto& p : lightset.pieces) {
            PieceGpu g{};
            Vec3 pos = p.kind == LightPiece::Distant ? p.pos : p.pos - vp;
            set4(g.pos, pos.x, pos.y, pos.z, p.nverts ? 4.0 : static_cast<double>(p.kind));
            set4(g.axis, p.axis.x, p.axis.y, p.axis.z, p.size);
            // Nearer than 4 times its size (squared: 16 x area), a polygon piece is done exactly.
            set4(g.extra, p.length, p.nverts, 16 * p.size, 0);
            for (int k = 0; k < 4 && p.nverts; ++k) {
                Vec3 q = p.poly[k < p.nverts ? k : 0] - vp; // a triangle closes on its first corner
                set4(g.v[k], q.x, q.y, q.z, 0);
            }
            pg.push_back(g);
        }
        upload_ssbo(1, pg.data(), pg.size() * sizeof(PieceGpu));
        upload_ssbo(2, light_gpu.data(), light_gpu.size() * sizeof(LightGpu));
        std::vector<BgGpu> bgs;
        for (auto& b : lightset.background) {
            BgGpu g{};
            set4(g.dir, b.dir.x, b.dir.y, b.dir.z, b.cos_half);
            set4(g.rad, b.radiance.r, b.radiance.g, b.radiance.b, b.surface);
            bgs.push_back(g);
        }
        upload_ssbo(3, bgs.data(), bgs.size() * sizeof(BgGpu));
        upload_ssbo(4, nullptr, 0);

        bool curved = mesh.count(Mesh::OpaqueCurved) + mesh.count(Mesh::TransparentCurved) > 0;
        bool transparent =
            mesh.count(Mesh::TransparentFlat) + mesh.count(Mesh::TransparentCurved) > 0;
        const std::string features = shader_features();
        GLuint vs = compile_shader("vertex", GL_VERTEX_SHADER,
                                   std::string(shaders::kCommon) + shaders::kMainVertex);
        auto program = [&](const std::string& name, const std::string& fragment) {
            GLuint fs = compile_shader(name, GL_FRAGMENT_SHADER, fragment);
            GLuint p = link_program(name, vs, fs);
            glDeleteShader(fs);
            return p;
        };
        for (int k = 0; k < (curved ? 2 : 1); ++k) {
            std::string head = std::string(shaders::kCommon) + features +
                               (view.type == 'v' || view.type == 'l' ? "" : "#define RADIAL 1\n") +
                               (k ? std::string("#define CURVED 1\n") + shaders::kExactOffset : "");
            std::string tag = k ? " (curved)" : "";
            depth[k].id =
                program("depth" + tag, head + shaders::kFragmentCommon + shaders::kDepthFragment);
            main[k].id =
                program("main" + tag, head + shaders::kFragmentCommon + shaders::kMainFragment);
            if (transparent)
                trans[k].id = program("transparent" + tag, head + "#define TRANSPARENT 1\n" +
                                                               shaders::kFragmentCommon +
                                                               shaders::kMainFragment);
            shadow[k].id = program("shadow" + tag, head + shaders::kShadowFragment);
            // The shadow passes' fixed vertex uniforms: no reflection, no clip planes, casters
            // only.
            float id4[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
            Prog& sp = shadow[k];
            glProgramUniformMatrix4fv(sp.id, sp["u_model"], 1, GL_TRUE, id4);
            glProgramUniform4f(sp.id, sp["u_clip0"], 0, 0, 0, 1);
            glProgramUniform4f(sp.id, sp["u_clip1"], 0, 0, 0, 1);
            glProgramUniform1i(sp.id, sp["u_casters"], 1);
        }
        glDeleteShader(vs);
        // The distant sources seen where no surface is; without them the targets are cleared.
        if (!lightset.background.empty())
            bg.id = build_program("background", shaders::kBackgroundVertex,
                                  shaders::kBackgroundFragment);

        // Placeholder textures so every sampler is complete even when a scene has no use for it.
        cube_shadow = make_depth_cube_array(1, 1);
        dir_shadow = make_depth_2d_array(1, 1);
        env = make_env_array(1, 1);
        check_gl("setting up the scene");
    }

    // "Leave out what a scene does not need": the shading code is compiled with only the
    // features the scene uses (llvmpipe takes about 0.5 s of CPU to compile the whole of it the
    // first time; Mesa's shader cache keeps each variant for later runs).
    std::string shader_features() const {
        bool poly = false, round = false, distant = false, spot = false;
        for (auto& p : lightset.pieces) {
            poly |= p.nverts > 0;
            round |= p.kind == LightPiece::Sphere || p.kind == LightPiece::Cylinder;
            distant |= p.kind == LightPiece::Distant;
        }
        bool trans = false, glass = false, pure = false, rough = false;
        for (const auto& srf : scene.surfaces) {
            if (!visible_to_view(srf)) continue;
            const Material& m = shading_material(srf);
            spot |= m.type == MatType::Spotlight;
            trans |= m.type == MatType::Trans;
            glass |= m.type == MatType::Glass || m.type == MatType::Dielectric ||
                     m.type == MatType::Interface;
            pure |= pure_specular(m);
            rough |= (m.type == MatType::Plastic || m.type == MatType::Metal ||
                      m.type == MatType::Trans) &&
                     m.spec > kFtiny && !pure_specular(m);
        }
        std::string f;
        auto add = [&](bool on, const char* name) {
            if (on) f += std::string("#define ") + name + " 1\n";
        };
        add(poly, "HAS_POLYGON_SOURCES");
        add(round, "HAS_ROUND_SOURCES");
        add(distant, "HAS_DISTANT_SOURCES");
        add(spot, "HAS_SPOTLIGHTS");
        add(trans, "HAS_TRANS");
        add(glass, "HAS_GLASS");
        add(pure, "HAS_PURE_SPECULAR");
        add(rough, "HAS_ROUGH_SPECULAR");
        return f;
    }

    void upload_ssbo(int binding, const void* data, size_t bytes) {
        static const float zero[16] = {0};
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, ssbo[binding]);
        glBufferData(GL_SHADER_STORAGE_BUFFER, bytes ? bytes : sizeof(zero), bytes ? data : zero,
                     GL_DYNAMIC_DRAW);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, ssbo[binding]);
    }

    int face_resolution() const {
        // Finest angle between neighbouring pixels of the view, sampled over the image; the cube
        // face at its centre has texels of 2 / F radians.
        double best = kPi;
        for (int j = 0; j <= 16; ++j)
            for (int i = 0; i <= 16; ++i) {
                double x = (i + 0.5) / 17.5, y = (j + 0.5) / 17.5;
                Vec3 o1, d1, o2, d2, o3, d3;
                if (view.ray(x, y, o1, d1) < 0 || view.ray(x + 1.0 / xres, y, o2, d2) < 0 ||
                    view.ray(x, y + 1.0 / yres, o3, d3) < 0)
                    continue;
                best = std::min(best, std::acos(std::min(1.0, dot(d1, d2))));
                best = std::min(best, std::acos(std::min(1.0, dot(d1, d3))));
            }
        int f = static_cast<int>(std::ceil(2.0 / std::max(best, 1e-6)));
        return std::max(64, std::min(4096, f));
    }

    void build_surfaces() {
        surf_gpu.resize(scene.surfaces.size());
        int nplanar = 0;
        for (const auto& s : scene.surfaces) {
            SurfGpu g{};
            const Material& m = shading_material(s);
            int kind = shaders::kPlastic;
            switch (m.type) {
            case MatType::Plastic:
                kind = shaders::kPlastic;
                break;
            case MatType::Metal:
                kind = shaders::kMetal;
                break;
            case MatType::Trans:
                kind = shaders::kTrans;
                break;
            case MatType::Mirror:
                kind = shaders::kMirror;
                break;
            case MatType::Glass:
                kind = shaders::kGlass;
                break;
            case MatType::Dielectric:
            case MatType::Interface:
                kind = shaders::kDielectric;
                break;
            default:
                kind = shaders::kEmitter;
                break;
            }
            int bits = 0;
            // What stops shadow rays: not invisible illums, not glass, not a clear trans (Radiance
            // lets shadow rays through those); dielectrics refract them away, so they do stop.
            if (!visible_to_view(s) || m.type == MatType::Glass ||
                (m.type == MatType::Trans && m.rough <= kFtiny && m.tspec > kFtiny) ||
                m.type == MatType::Interface)
                bits |= shaders::kNoShadow;
            bool pure = pure_specular(m);
            if (pure) bits |= shaders::kPure;
            if (s.is_flat()) bits |= shaders::kFlat;
            bool reflector = (pure || m.type == MatType::Glass) && opt.reflections;
            if (reflector && s.is_flat() && nplanar < opt.max_mirrors) {
                bits |= shaders::kPlanarReflector;
                planar_reflectors.push_back(s.index);
                ++nplanar;
            }
            int env_layer = -1;
            if (reflector && pure && !s.is_flat() &&
                static_cast<int>(env_surfaces.size()) < opt.max_env_maps) {
                env_layer = static_cast<int>(env_surfaces.size());
                env_surfaces.push_back(s.index);
            }
            int shape = 0;
            if (s.type == SurfType::Sphere || s.type == SurfType::Bubble) {
                shape = 1;
                Vec3 c = s.p0 - vp;
                set4(g.geo, c.x, c.y, c.z, s.r0);
            } else if (s.type == SurfType::Ring) {
                shape = 3;
                Vec3 c = s.p0 - vp;
                set4(g.geo, c.x, c.y, c.z, s.r0);
                set4(g.geo2, s.normal.x, s.normal.y, s.normal.z, s.r1);
            } else if (!s.is_flat() && s.type != SurfType::Source) {
                shape = 2;
                Vec3 c = s.p0 - vp;
                Vec3 ax = s.p1 - s.p0;
                double h = normalize(ax);
                set4(g.geo, c.x, c.y, c.z, s.r0);
                set4(g.geo2, ax.x, ax.y, ax.z, (s.r1 - s.r0) / h);
                g.albedo[3] = static_cast<float>(h);
            }
            set4(g.color, m.color.r, m.color.g, m.color.b, m.spec);
            set4(g.mat, m.rough * m.rough, m.trans, m.tspec, m.rindex);
            set4(g.spot, 0, 0, 0, -2);
            if (m.type == MatType::Spotlight) {
                Vec3 a = normalized(m.spot_dir);
                set4(g.spot, a.x, a.y, a.z, std::cos(m.spot_angle * kPi / 360));
            }
            if (kind != shaders::kEmitter)
                set4(g.albedo, m.color.r, m.color.g, m.color.b, g.albedo[3]);
            g.flags[0] = shape;
            g.flags[1] = kind;
            g.flags[2] = env_layer;
            g.flags[3] = bits;
            surf_gpu[s.index] = g;
        }
        stats.mirrors = static_cast<int>(planar_reflectors.size());
        stats.env_maps = static_cast<int>(env_surfaces.size());
    }

    void build_lights() {
        light_gpu.clear();
        for (auto& L : lightset.lights) {
            LightGpu g{};
            set4(g.rad, L.radiance.r, L.radiance.g, L.radiance.b, L.maxrad);
            if (L.distant) {
                set4(g.centre, L.dir.x, L.dir.y, L.dir.z, 0);
                ++stats.distant_lights;
            } else {
                Vec3 c = L.centre - vp;
                double far = 0;
                for (int i = 0; i < 8; ++i) {
                    Vec3 q((i & 1) ? scene_hi.x : scene_lo.x, (i & 2) ? scene_hi.y : scene_lo.y,
                           (i & 4) ? scene_hi.z : scene_lo.z);
                    far = std::max(far, length(q - c));
                }
                set4(g.centre, c.x, c.y, c.z, far * 1.01 + 1e-9);
                ++stats.point_lights;
            }
            if (L.spot)
                set4(g.spot, L.spot_aim.x, L.spot_aim.y, L.spot_aim.z, L.spot_cos);
            else
                set4(g.spot, 0, 0, 0, -2);
            set4(g.misc, L.spot_flen, -1, L.distant ? 1 : 0, 0);
            g.range[0] = L.first_piece;
            g.range[1] = L.pieces;
            light_gpu.push_back(g);
        }
    }

    GLuint make_depth_cube_array(int res, int cubes) {
        GLuint t;
        glGenTextures(1, &t);
        glBindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, t);
        glTexStorage3D(GL_TEXTURE_CUBE_MAP_ARRAY, 1, GL_DEPTH_COMPONENT32F, res, res, 6 * cubes);
        shadow_params(GL_TEXTURE_CUBE_MAP_ARRAY);
        return t;
    }
    GLuint make_depth_2d_array(int res, int layers) {
        GLuint t;
        glGenTextures(1, &t);
        glBindTexture(GL_TEXTURE_2D_ARRAY, t);
        glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_DEPTH_COMPONENT32F, res, res, layers);
        shadow_params(GL_TEXTURE_2D_ARRAY);
        return t;
    }
    static void shadow_params(GLenum target) {
        glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    }
    GLuint make_env_array(int res, int cubes) {
        GLuint t;
        glGenTextures(1, &t);
        glBindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, t);
        glTexStorage3D(GL_TEXTURE_CUBE_MAP_ARRAY, 1, GL_RGBA32F, res, res, 6 * cubes);
        glTexParameteri(GL_TEXTURE_CUBE_MAP_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_CUBE_MAP_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_CUBE_MAP_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_CUBE_MAP_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        return t;
    }

    void draw_range(int k) {
        if (mesh.count(k))
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.count(k)), GL_UNSIGNED_INT,
                           reinterpret_cast<void*>(mesh.start[k] * sizeof(uint32_t)));
    }
    bool has_curved() const { return main[1].id != 0; }

    // Casters drawn a second time as 3-pixel-wide outlines: the map's occluders grow by a texel,
    // so light cannot leak through the seams where a closed room's walls meet (a caster's edge is
    // otherwise covered only where texel centres fall inside it).
    void draw_casters() {
        for (int k = 0; k < 2; ++k) {
            if (k && !has_curved()) break;
            glUseProgram(shadow[k].id);
            for (int pass = 0; pass < 2; ++pass) {
                glPolygonMode(GL_FRONT_AND_BACK, pass ? GL_LINE : GL_FILL);
                glLineWidth(pass ? 3.0f : 1.0f);
                draw_range(k ? Mesh::OpaqueCurved : Mesh::OpaqueFlat);
                draw_range(k ? Mesh::TransparentCurved : Mesh::TransparentFlat);
            }
        }
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        glLineWidth(1.0f);
    }

    // Shadow-pass uniforms go to both shadow programs.
    void shadow_uniform1i(const char* n, int v) {
        for (auto& p : shadow)
            if (p.id) glProgramUniform1i(p.id, p[n], v);
    }
    void shadow_uniform1f(const char* n, float v) {
        for (auto& p : shadow)
            if (p.id) glProgramUniform1f(p.id, p[n], v);
    }
    void shadow_uniform3f(const char* n, float x, float y, float z) {
        for (auto& p : shadow)
            if (p.id) glProgramUniform3f(p.id, p[n], x, y, z);
    }
    void shadow_matrix(const Mat4& m) {
        float f[16];
        for (int i = 0; i < 16; ++i)
            f[i] = static_cast<float>(m[i]);
        for (auto& p : shadow)
            if (p.id) glProgramUniformMatrix4fv(p.id, p["u_proj"], 1, GL_TRUE, f);
    }

    // Eye-relative positions of what the view sees, from a small depth-only render: where the
    // distant sources' shadow cascades must be sharp.
    std::vector<Vec3> visible_points() {
        std::vector<Vec3> pts;
        std::vector<View> views;
        int w, h;
        bool radial = !(view.type == 'v' || view.type == 'l');
        if (!radial) {
            views.push_back(view);
            double s = std::min(1.0, 160.0 / std::max(xres, yres));
            w = std::max(8, static_cast<int>(xres * s));
            h = std::max(8, static_cast<int>(yres * s));
        } else {
            for (int f = 0; f < 6; ++f)
                views.push_back(face_view(f));
            w = h = 64;
        }
        GLuint f = 0, r = 0;
        glGenFramebuffers(1, &f);
        glGenRenderbuffers(1, &r);
        glBindFramebuffer(GL_FRAMEBUFFER, f);
        glBindRenderbuffer(GL_RENDERBUFFER, r);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        glViewport(0, 0, w, h);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_GREATER);
        glDepthMask(GL_TRUE);
        glEnable(GL_CLIP_DISTANCE0);
        glEnable(GL_CLIP_DISTANCE1);
        std::vector<float> z(static_cast<size_t>(w) * h);
        for (auto& v : views) {
            PassSetup ps = main_setup(v, w, h, radial ? 2 : (v.type == 'l' ? 1 : 0));
            glClearDepth(0.0);
            glClear(GL_DEPTH_BUFFER_BIT);
            for (int k = 0; k < (has_curved() ? 2 : 1); ++k) {
                set_depth_uniforms(depth[k], ps);
                draw_range(k ? Mesh::OpaqueCurved : Mesh::OpaqueFlat);
                draw_range(k ? Mesh::TransparentCurved : Mesh::TransparentFlat);
            }
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, z.data());
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    float zz = z[static_cast<size_t>(y) * w + x];
                    if (zz <= 0) continue;
                    double xs = (x + 0.5) / w + v.hoff - 0.5, ys = (y + 0.5) / h + v.voff - 0.5;
                    Vec3 plane = v.hvec * (xs * v.hn) + v.vvec * (ys * v.vn);
                    if (v.type == 'l')
                        pts.push_back(plane + v.dir_unit * (ps.far - zz * (ps.far - ps.near)));
                    else
                        pts.push_back((v.dir_unit + plane) * (ps.near / zz));
                }
        }
        glDisable(GL_CLIP_DISTANCE0);
        glDisable(GL_CLIP_DISTANCE1);
        glDeleteRenderbuffers(1, &r);
        glDeleteFramebuffers(1, &f);
        return pts;
    }

    struct CascadeGpu {
        float m[16]; // column-major
        float p[4];
    };

    // An orthographic camera along -dir (the way the light travels) over the light-space box
    // [x0,x1] x [y0,y1] (along h, v), from t0 to t1 along the travel direction.
    CascadeGpu render_cascade(const Light& L, int layer, double x0, double x1, double y0, double y1,
                              double t0, double t1) {
        View lv;
        lv.type = 'l';
        lv.vdir = -L.dir;
        lv.vup = perpendicular(L.dir);
        lv.horiz = std::max(x1 - x0, 1e-9);
        lv.vert = std::max(y1 - y0, 1e-9);
        lv.setup();
        Vec3 pos = lv.hvec * (0.5 * (x0 + x1)) + lv.vvec * (0.5 * (y0 + y1)) + lv.dir_unit * t0;
        double far = std::max(t1 - t0, 1e-9);
        shadow_uniform3f("u_centre", static_cast<float>(pos.x), static_cast<float>(pos.y),
                         static_cast<float>(pos.z));
        shadow_uniform3f("u_dir", static_cast<float>(lv.dir_unit.x),
                         static_cast<float>(lv.dir_unit.y), static_cast<float>(lv.dir_unit.z));
        shadow_uniform1f("u_far", static_cast<float>(far));
        shadow_uniform1i("u_mode", 1);
        glViewport(0, 0, opt.shadow_res, opt.shadow_res);
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, dir_shadow, 0, layer);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        Camera cam = make_camera(lv, pos, opt.shadow_res, opt.shadow_res, 0, far);
        shadow_matrix(cam.m);
        draw_casters();
        const Vec3 &h = lv.hvec, &vv = lv.vvec, &d = lv.dir_unit;
        double hn = lv.hn, vn = lv.vn;
        Mat4 sm = {h.x / hn,  h.y / hn,  h.z / hn,  -dot(h, pos) / hn + 0.5,
                   vv.x / vn, vv.y / vn, vv.z / vn, -dot(vv, pos) / vn + 0.5,
                   d.x / far, d.y / far, d.z / far, -dot(d, pos) / far,
                   0,         0,         0,         1};
        CascadeGpu c{};
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
                c.m[4 * j + i] = static_cast<float>(sm[4 * i + j]);
        c.p[0] = static_cast<float>(layer);
        c.p[1] = static_cast<float>(std::max(hn, vn) / opt.shadow_res);
        ++stats.shadow_maps;
        return c;
    }

    void render_shadow_maps() {
        if (!opt.shadows || lightset.lights.empty()) return;
        int npoint = 0, ndist = 0;
        for (auto& L : lightset.lights)
            (L.distant ? ndist : npoint)++;
        GLint max_layers = 0;
        glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
        int ncubes = std::min(npoint, max_layers / 6);
        // Keep all cube maps within about 256 MB of depth texels.
        cube_res = opt.shadow_res;
        while (cube_res > 64 && static_cast<double>(cube_res) * cube_res * 24.0 * ncubes > 256e6)
            cube_res /= 2;
        // Distant sources: cascades fitted to what the view sees, split by distance from the eye
        // (after Zhang et al.'s parallel-split shadow maps), then one map over the whole scene.
        const int kSplits = 4;
        std::vector<Vec3> pts;
        if (ndist) pts = visible_points();
        int per_light = (pts.empty() ? 0 : kSplits) + 1;
        int nd = std::min(ndist, max_layers / per_light);
        if (ncubes) {
            glDeleteTextures(1, &cube_shadow);
            cube_shadow = make_depth_cube_array(cube_res, ncubes);
        }
        if (nd) {
            glDeleteTextures(1, &dir_shadow);
            dir_shadow = make_depth_2d_array(opt.shadow_res, nd * per_light);
        }
        if (!sfbo) glGenFramebuffers(1, &sfbo);
        glBindFramebuffer(GL_FRAMEBUFFER, sfbo);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glEnable(GL_CLIP_DISTANCE0);
        int cube_layer = 0, dir_layer = 0;
        std::vector<CascadeGpu> cascades;
        std::vector<double> dist(pts.size());
        double dmin = kHuge, dmax = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
            dist[i] = length(pts[i]);
            dmin = std::min(dmin, dist[i]);
            dmax = std::max(dmax, dist[i]);
        }
        dmin = std::max(dmin, dmax * 1e-4);
        for (size_t li = 0; li < lightset.lights.size(); ++li) {
            const Light& L = lightset.lights[li];
            LightGpu& g = light_gpu[li];
            shadow_uniform1i("u_exclude", L.surface);
            if (!L.distant) {
                if (cube_layer >= ncubes) continue;
                Vec3 c(g.centre[0], g.centre[1], g.centre[2]);
                shadow_uniform3f("u_centre", g.centre[0], g.centre[1], g.centre[2]);
                shadow_uniform1f("u_far", g.centre[3]);
                shadow_uniform1i("u_mode", 0);
                glViewport(0, 0, cube_res, cube_res);
                for (int f = 0; f < 6; ++f) {
                    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, cube_shadow, 0,
                                              6 * cube_layer + f);
                    glClearDepth(1.0);
                    glClear(GL_DEPTH_BUFFER_BIT);
                    Camera cam =
                        make_camera(face_view(f), c, cube_res, cube_res, g.centre[3] * 1e-6, 0);
                    shadow_matrix(cam.m);
                    draw_casters();
                }
                g.misc[1] = static_cast<float>(cube_layer++);
                ++stats.shadow_maps;
                continue;
            }
            if (dir_layer >= nd) continue;
            View basis;
            basis.vdir = -L.dir;
            basis.vup = perpendicular(L.dir);
            basis.setup();
            const Vec3 &hv = basis.hvec, &vv = basis.vvec, &dv = basis.dir_unit;
            double tlo = kHuge, thi = -kHuge, xlo = kHuge, xhi = -kHuge, ylo = kHuge, yhi = -kHuge;
            for (int i = 0; i < 8; ++i) {
                Vec3 q((i & 1) ? scene_hi.x : scene_lo.x, (i & 2) ? scene_hi.y : scene_lo.y,
                       (i & 4) ? scene_hi.z : scene_lo.z);
                tlo = std::min(tlo, dot(q, dv));
                thi = std::max(thi, dot(q, dv));
                xlo = std::min(xlo, dot(q, hv));
                xhi = std::max(xhi, dot(q, hv));
                ylo = std::min(ylo, dot(q, vv));
                yhi = std::max(yhi, dot(q, vv));
            }
            double pad = 1e-3 * (thi - tlo) + 1e-9;
            g.range[2] = static_cast<int32_t>(cascades.size());
            if (!pts.empty()) {
                for (int k = 0; k < kSplits; ++k) {
                    auto split = [&](int i) { // logarithmic: equal texels per pixel at every split
                        return dmin * std::pow(dmax / dmin, static_cast<double>(i) / kSplits);
                    };
                    double d0 = k == 0 ? 0 : split(k), d1 = k == kSplits - 1 ? kHuge : split(k + 1);
                    double x0 = kHuge, x1 = -kHuge, y0 = kHuge, y1 = -kHuge, t1 = -kHuge;
                    for (size_t i = 0; i < pts.size(); ++i) {
                        if (dist[i] < d0 || dist[i] > d1) continue;
                        double px = dot(pts[i], hv), py = dot(pts[i], vv);
                        x0 = std::min(x0, px);
                        x1 = std::max(x1, px);
                        y0 = std::min(y0, py);
                        y1 = std::max(y1, py);
                        t1 = std::max(t1, dot(pts[i], dv));
                    }
                    if (x1 < x0) continue;
                    // Margins: the sampled points are a 160-pixel sketch of the view.
                    double mx = 0.05 * (x1 - x0) + 1e-6 * (xhi - xlo),
                           my = 0.05 * (y1 - y0) + 1e-6 * (yhi - ylo);
                    cascades.push_back(render_cascade(
                        L, dir_layer++, std::max(xlo, x0 - mx), std::min(xhi, x1 + mx),
                        std::max(ylo, y0 - my), std::min(yhi, y1 + my), tlo - pad,
                        std::min(thi, t1 + 0.05 * (thi - tlo)) + pad));
                }
            }
            cascades.push_back(
                render_cascade(L, dir_layer++, xlo, xhi, ylo, yhi, tlo - pad, thi + pad));
            g.range[3] = static_cast<int32_t>(cascades.size()) - g.range[2];
            g.misc[1] = 0;
        }
        glDisable(GL_CLIP_DISTANCE0);
        upload_ssbo(2, light_gpu.data(), light_gpu.size() * sizeof(LightGpu));
        upload_ssbo(4, cascades.data(), cascades.size() * sizeof(CascadeGpu));
        check_gl("rendering shadow maps");
    }

    struct PassSetup {
        Camera cam;
        Mat4 model = identity();
        std::array<double, 4> clip0{0, 0, 0, 1};
        Vec3 eye;     // shading eye (eye-relative)
        Vec3 ray_dir; // parallel views: every ray
        bool parallel = false;
        int zmode = 0;
        double radial_near = 0, radial_far = 0;
        int exclude = -1;
        bool use_env = true;
        bool mirror_bg = false;
        Vec3 mirror_normal;
        double near = 0, far = 0; // the camera's depth range
    };

    void set_depth_uniforms(Prog& p, const PassSetup& s) {
        glUseProgram(p.id);
        upload(p["u_proj"], s.cam.m);
        upload(p["u_model"], s.model);
        glUniform4f(p["u_clip0"], static_cast<float>(s.clip0[0]), static_cast<float>(s.clip0[1]),
                    static_cast<float>(s.clip0[2]), static_cast<float>(s.clip0[3]));
        const View& v = s.cam.v;
        if (view.vaft > kFtiny && s.zmode != 2)
            glUniform4f(p["u_clip1"], static_cast<float>(-v.dir_unit.x),
                        static_cast<float>(-v.dir_unit.y), static_cast<float>(-v.dir_unit.z),
                        static_cast<float>(view.vaft));
        else
            glUniform4f(p["u_clip1"], 0, 0, 0, 1);
        glUniform1i(p["u_exclude"], s.exclude);
        glUniform2f(p["u_radial_clip"], static_cast<float>(s.radial_near),
                    static_cast<float>(s.radial_far));
        glUniform3f(p["u_cam"], static_cast<float>(s.cam.pos.x), static_cast<float>(s.cam.pos.y),
                    static_cast<float>(s.cam.pos.z));
        glUniform3f(p["u_fwd"], static_cast<float>(v.dir_unit.x), static_cast<float>(v.dir_unit.y),
                    static_cast<float>(v.dir_unit.z));
        glUniform1i(p["u_cam_parallel"], v.type == 'l' ? 1 : 0);
        glUniform1f(p["u_near"], static_cast<float>(s.near));
        glUniform1f(p["u_far"], static_cast<float>(s.far));
        glUniform1f(p["u_depth_scale"], 1.0f);
    }

    void set_main_uniforms(Prog& p, const PassSetup& s) {
        set_depth_uniforms(p, s);
        const View& v = s.cam.v;
        glUniform3f(p["u_eye"], static_cast<float>(s.eye.x), static_cast<float>(s.eye.y),
                    static_cast<float>(s.eye.z));
        glUniform1i(p["u_parallel"], s.parallel ? 1 : 0);
        Vec3 d = s.parallel ? s.ray_dir : v.dir_unit;
        glUniform3f(p["u_vdir"], static_cast<float>(d.x), static_cast<float>(d.y),
                    static_cast<float>(d.z));
        glUniform1f(p["u_vfore"], static_cast<float>(view.vfore));
        glUniform1i(p["u_zmode"], s.zmode);
        glUniform3f(p["u_ambient"], static_cast<float>(opt.ambient.r),
                    static_cast<float>(opt.ambient.g), static_cast<float>(opt.ambient.b));
        glUniform1f(p["u_cube_res"], static_cast<float>(cube_res));
        glUniform1i(p["u_use_env"], s.use_env && !env_surfaces.empty() ? 1 : 0);
        glUniform1i(p["u_nlights"], static_cast<int>(lightset.lights.size()));
    }

    void draw_background(const PassSetup& s) {
        glUseProgram(bg.id);
        const View& v = s.cam.v;
        glUniform1i(bg["u_nbg"], static_cast<int>(lightset.background.size()));
        glUniform2f(bg["u_size"], static_cast<float>(s.cam.w), static_cast<float>(s.cam.h));
        glUniform3f(bg["u_h"], static_cast<float>(v.hvec.x), static_cast<float>(v.hvec.y),
                    static_cast<float>(v.hvec.z));
        glUniform3f(bg["u_v"], static_cast<float>(v.vvec.x), static_cast<float>(v.vvec.y),
                    static_cast<float>(v.vvec.z));
        glUniform3f(bg["u_d"], static_cast<float>(v.dir_unit.x), static_cast<float>(v.dir_unit.y),
                    static_cast<float>(v.dir_unit.z));
        glUniform1f(bg["u_hn"], static_cast<float>(v.hn));
        glUniform1f(bg["u_vn"], static_cast<float>(v.vn));
        glUniform1f(bg["u_hoff"], static_cast<float>(v.hoff));
        glUniform1f(bg["u_voff"], static_cast<float>(v.voff));
        glUniform1i(bg["u_parallel"], v.type == 'l' ? 1 : 0);
        glUniform4f(bg["u_mirror"], static_cast<float>(s.mirror_normal.x),
                    static_cast<float>(s.mirror_normal.y), static_cast<float>(s.mirror_normal.z),
                    s.mirror_bg ? 1.0f : 0.0f);
        glDepthFunc(GL_GEQUAL);
        glDepthMask(GL_FALSE);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_GREATER);
    }

    void bind_textures() {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, cube_shadow);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D_ARRAY, dir_shadow);
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_CUBE_MAP_ARRAY, env);
    }

    // Opaque surfaces, the background, then transparent ones (light added and what lies behind
    // multiplied by dual-source blending; then their G-buffer values). `gbuffer` says whether the
    // target has the four attachments of the G-buffer or colour only.
    void draw_passes(const PassSetup& s, bool gbuffer) {
        bind_textures();
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_GREATER);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glEnable(GL_CLIP_DISTANCE0);
        glEnable(GL_CLIP_DISTANCE1);
        static const GLenum all[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                      GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
        static const GLenum gb_only[4] = {GL_NONE, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                          GL_COLOR_ATTACHMENT3};
        static const GLenum none[1] = {GL_NONE};
        const int nk = has_curved() ? 2 : 1;
        const int opaque[2] = {Mesh::OpaqueFlat, Mesh::OpaqueCurved};
        const int clear[2] = {Mesh::TransparentFlat, Mesh::TransparentCurved};
        // Depth first, then shade each pixel once: polygons with GL_EQUAL on the same invariant
        // positions, curved surfaces with GL_GEQUAL on their exact depth raised by 1e-6.
        glDrawBuffers(1, none);
        for (int k = 0; k < nk; ++k) {
            set_depth_uniforms(depth[k], s);
            draw_range(opaque[k]);
        }
        glDrawBuffers(gbuffer ? gbuffer_attachments() : 1, all);
        glDepthMask(GL_FALSE);
        for (int k = 0; k < nk; ++k) {
            set_main_uniforms(main[k], s);
            glUniform1f(main[k]["u_depth_scale"], 1.000001f);
            glDepthFunc(k ? GL_GEQUAL : GL_EQUAL);
            draw_range(opaque[k]);
        }
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_GREATER);
        // Without distant sources the background is nothing, which the targets were cleared to.
        if (!lightset.background.empty()) draw_background(s);
        if (trans[0].id) {
            glDrawBuffers(1, all);
            glEnable(GL_BLEND);
            glBlendFunc(GL_ONE, GL_SRC1_COLOR);
            glDepthMask(GL_FALSE);
            for (int k = 0; k < nk; ++k) {
                set_main_uniforms(trans[k], s);
                draw_range(clear[k]);
            }
            // Mesa checks the dual-source factors against the draw buffers even with blending off.
            glBlendFunc(GL_ONE, GL_ZERO);
            glDisable(GL_BLEND);
            glDepthMask(GL_TRUE);
            if (gbuffer) {
                glDrawBuffers(gbuffer_attachments(), gb_only);
                for (int k = 0; k < nk; ++k) {
                    set_main_uniforms(main[k], s);
                    draw_range(clear[k]);
                }
            }
        }
        glDisable(GL_CLIP_DISTANCE0);
        glDisable(GL_CLIP_DISTANCE1);
    }

    void ensure_fbo(int w, int h) {
        if (fbo && fbo_w == w && fbo_h == h) return;
        if (!fbo) {
            glGenFramebuffers(1, &fbo);
            glGenRenderbuffers(5, rb);
        }
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        for (int i = 0; i < gbuffer_attachments(); ++i) {
            glBindRenderbuffer(GL_RENDERBUFFER, rb[i]);
            glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_RENDERBUFFER,
                                      rb[i]);
        }
        glBindRenderbuffer(GL_RENDERBUFFER, rb[4]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[4]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw Error(ErrorKind::System, "cannot make a " + std::to_string(w) + "x" +
                                               std::to_string(h) + " floating-point G-buffer");
        fbo_w = w;
        fbo_h = h;
    }

    void ensure_mirror_fbo(int w, int h) {
        if (mfbo && mfbo_w == w && mfbo_h == h) return;
        if (!mfbo) {
            glGenFramebuffers(1, &mfbo);
            glGenRenderbuffers(2, mrb);
        }
        glBindFramebuffer(GL_FRAMEBUFFER, mfbo);
        glBindRenderbuffer(GL_RENDERBUFFER, mrb[0]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, mrb[0]);
        glBindRenderbuffer(GL_RENDERBUFFER, mrb[1]);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, mrb[1]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw Error(ErrorKind::System, "cannot make the mirror frame buffer");
        mfbo_w = w;
        mfbo_h = h;
    }

    double near_plane(const View& v) const {
        if (v.vfore > kFtiny) return v.vfore;
        return std::max(scene_far * 1e-7, 1e-30);
    }

    PassSetup main_setup(const View& v, int w, int h, int zmode) {
        PassSetup s;
        double nr = zmode == 2 ? scene_far * 1e-7 : near_plane(v);
        double fr = scene_far * 1.01 + nr;
        if (v.type == 'l') nr = v.vfore;
        s.near = nr;
        s.far = std::max(fr, nr + 1e-9);
        s.cam = make_camera(v, Vec3(0, 0, 0), w, h, s.near, s.far);
        s.parallel = v.type == 'l';
        s.ray_dir = v.dir_unit;
        s.zmode = zmode;
        if (zmode == 2) {
            s.radial_near = view.vfore;
            s.radial_far = view.vaft > kFtiny ? view.vaft : 0;
        }
        return s;
    }

    static void read_attachment(int i, int w, int h, std::vector<float>& rgba) {
        rgba.resize(4 * static_cast<size_t>(w) * h);
        glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    }

    Frame render_view(const View& v, int w, int h, int zmode) {
        ensure_fbo(w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, w, h);
        glDisable(GL_SCISSOR_TEST);
        static const GLenum all[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                      GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
        glDrawBuffers(gbuffer_attachments(), all);
        // Colour attachments need no clear when the background pass writes every pixel left
        // uncovered; without distant sources it is skipped and they start as "nothing".
        if (lightset.background.empty()) {
            const float zero[4] = {0, 0, 0, 0}, nothing_nz[4] = {0, 0, 0, 1e10f};
            for (int i = 0; i < gbuffer_attachments(); ++i)
                glClearBufferfv(GL_COLOR, i, i == 1 ? nothing_nz : zero);
        }
        glClearDepth(0.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        PassSetup s = main_setup(v, w, h, zmode);
        draw_passes(s, true);
        // llvmpipe's threads start rasterising at a flush: the frame's memory is then allocated
        // while they draw, not before.
        glFlush();
        check_gl("drawing the view");

        Frame f;
        f.width = w;
        f.height = h;
        size_t n = static_cast<size_t>(w) * h;
        f.color.resize(3 * n);
        f.normal.resize(3 * n);
        f.depth.resize(n);
        f.albedo.resize(3 * n);
        f.id.resize(n);
        // One attachment at a time through one buffer: GL reads the bottom row first, frames
        // store the top first.
        std::vector<float> px, refl;
        auto unpack = [&](int attachment, std::vector<float>& rgb, auto&& fourth) {
            read_attachment(attachment, w, h, px);
            for (int row = 0; row < h; ++row) {
                const float* src = &px[4 * static_cast<size_t>(h - 1 - row) * w];
                size_t dst = static_cast<size_t>(row) * w;
                float* out = &rgb[3 * dst];
                for (int x = 0; x < w; ++x) {
                    out[3 * x] = src[4 * x];
                    out[3 * x + 1] = src[4 * x + 1];
                    out[3 * x + 2] = src[4 * x + 2];
                    fourth(dst + x, src[4 * x + 3]);
                }
            }
        };
        unpack(0, f.color, [](size_t, float) {});
        unpack(1, f.normal, [&](size_t i, float z) { f.depth[i] = z; });
        unpack(2, f.albedo,
               [&](size_t i, float id) { f.id[i] = static_cast<uint32_t>(id + 0.5f); });
        if (!planar_reflectors.empty()) read_attachment(3, w, h, refl);
        if (!planar_reflectors.empty()) add_mirror_images(v, s, f, refl);
        return f;
    }

    // Each planar reflector seen in the frame: the scene reflected in its plane, drawn over the
    // pixels where the reflector is the visible surface, weighted by its reflectance.
    void add_mirror_images(const View& v, const PassSetup& base, Frame& f,
                           const std::vector<float>& refl) {
        int w = f.width, h = f.height;
        for (int si : planar_reflectors) {
            uint32_t want = static_cast<uint32_t>(si + 1);
            int x0 = w, x1 = -1, y0 = h, y1 = -1; // GL rows
            for (int row = 0; row < h; ++row)
                for (int x = 0; x < w; ++x)
                    if (f.id[static_cast<size_t>(row) * w + x] == want) {
                        int gy = h - 1 - row;
                        x0 = std::min(x0, x);
                        x1 = std::max(x1, x);
                        y0 = std::min(y0, gy);
                        y1 = std::max(y1, gy);
                    }
            if (x1 < 0) continue;
            const Surface& srf = scene.surfaces[si];
            Vec3 n = srf.normal;
            double c = srf.offset - dot(n, vp); // plane: dot(n, q) = c in eye-relative coordinates
            PassSetup s = base;
            s.model = {1 - 2 * n.x * n.x,
                       -2 * n.x * n.y,
                       -2 * n.x * n.z,
                       2 * c * n.x,
                       -2 * n.y * n.x,
                       1 - 2 * n.y * n.y,
                       -2 * n.y * n.z,
                       2 * c * n.y,
                       -2 * n.z * n.x,
                       -2 * n.z * n.y,
                       1 - 2 * n.z * n.z,
                       2 * c * n.z,
                       0,
                       0,
                       0,
                       1};
            double side;
            if (base.parallel) {
                side = dot(n, base.ray_dir) < 0 ? 1 : -1;
                s.ray_dir = base.ray_dir - n * (2 * dot(base.ray_dir, n));
            } else {
                side = -c >= 0 ? 1 : -1;
                s.eye = n * (2 * c);
            }
            s.clip0 = {side * n.x, side * n.y, side * n.z, -side * c};
            s.exclude = si;
            s.mirror_bg = true;
            s.mirror_normal = n;
            s.use_env = true;
            ensure_mirror_fbo(w, h);
            glBindFramebuffer(GL_FRAMEBUFFER, mfbo);
            glViewport(0, 0, w, h);
            glEnable(GL_SCISSOR_TEST);
            glScissor(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
            const float zero[4] = {0, 0, 0, 0};
            glDrawBuffer(GL_COLOR_ATTACHMENT0);
            glClearBufferfv(GL_COLOR, 0, zero);
            glClearDepth(0.0);
            glClear(GL_DEPTH_BUFFER_BIT);
            draw_passes(s, false);
            std::vector<float> img(4 * static_cast<size_t>(x1 - x0 + 1) * (y1 - y0 + 1));
            glReadBuffer(GL_COLOR_ATTACHMENT0);
            glReadPixels(x0, y0, x1 - x0 + 1, y1 - y0 + 1, GL_RGBA, GL_FLOAT, img.data());
            glDisable(GL_SCISSOR_TEST);
            check_gl("drawing a mirror image");
            int rw = x1 - x0 + 1;
            for (int gy = y0; gy <= y1; ++gy)
                for (int x = x0; x <= x1; ++x) {
                    size_t dst = static_cast<size_t>(h - 1 - gy) * w + x;
                    if (f.id[dst] != want) continue;
                    size_t src = static_cast<size_t>(gy - y0) * rw + (x - x0);
                    size_t gl_src = static_cast<size_t>(gy) * w + x;
                    for (int k = 0; k < 3; ++k)
                        f.color[3 * dst + k] += refl[4 * gl_src + k] * img[4 * src + k];
                }
        }
        (void)v;
    }

    void render_environment_maps() {
        if (env_surfaces.empty()) return;
        int res = opt.env_res;
        glDeleteTextures(1, &env);
        // Rendering reads the (still empty) placeholder, never the array being drawn into.
        GLuint target = make_env_array(res, static_cast<int>(env_surfaces.size()));
        env = make_env_array(1, 1);
        if (!efbo) {
            glGenFramebuffers(1, &efbo);
            glGenRenderbuffers(1, &erb);
        }
        glBindFramebuffer(GL_FRAMEBUFFER, efbo);
        glBindRenderbuffer(GL_RENDERBUFFER, erb);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, res, res);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, erb);
        glViewport(0, 0, res, res);
        for (size_t e = 0; e < env_surfaces.size(); ++e) {
            const Surface& s = scene.surfaces[env_surfaces[e]];
            Vec3 c =
                (s.type == SurfType::Sphere || s.type == SurfType::Bubble ? s.p0
                                                                          : (s.p0 + s.p1) * 0.5) -
                vp;
            for (int f = 0; f < 6; ++f) {
                glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, target, 0,
                                          static_cast<GLint>(6 * e + f));
                glDrawBuffer(GL_COLOR_ATTACHMENT0);
                const float zero[4] = {0, 0, 0, 0};
                glClearBufferfv(GL_COLOR, 0, zero);
                glClearDepth(0.0);
                glClear(GL_DEPTH_BUFFER_BIT);
                PassSetup ps;
                View fv = face_view(f);
                ps.near = scene_far * 1e-7;
                ps.far = scene_far * 2 + ps.near;
                ps.cam = make_camera(fv, c, res, res, ps.near, 0);
                ps.eye = c;
                ps.ray_dir = fv.dir_unit;
                ps.zmode = 2;
                ps.exclude = env_surfaces[e];
                ps.use_env = false;
                draw_passes(ps, false);
            }
        }
        glDeleteTextures(1, &env);
        env = target;
        check_gl("rendering environment maps");
    }

    Frame render() {
        if (view.type == 'v' || view.type == 'l')
            return render_view(view, xres, yres, view.type == 'l' ? 1 : 0);
        // Other view types: six perspective faces round the view point, then each output pixel
        // takes the face texel its own View::ray passes through.
        int fr = face_resolution();
        std::vector<Frame> faces;
        std::vector<View> fviews;
        for (int f = 0; f < 6; ++f) {
            View fv = face_view(f);
            fv.vp = view.vp;
            fviews.push_back(fv);
            faces.push_back(render_view(fv, fr, fr, 2));
            ++stats.cube_faces;
        }
        Frame out;
        out.width = xres;
        out.height = yres;
        size_t n = static_cast<size_t>(xres) * yres;
        out.color.assign(3 * n, 0.f);
        out.normal.assign(3 * n, 0.f);
        out.depth.assign(n, static_cast<float>(kHuge));
        out.albedo.assign(3 * n, 0.f);
        out.id.assign(n, 0);
        for (int row = 0; row < yres; ++row)
            for (int x = 0; x < xres; ++x) {
                Vec3 org, dir;
                if (view.ray((x + 0.5) / xres, 1.0 - (row + 0.5) / yres, org, dir) < 0) continue;
                int axis = 0;
                for (int k = 1; k < 3; ++k)
                    if (std::fabs(dir[k]) > std::fabs(dir[axis])) axis = k;
                int f = 2 * axis + (dir[axis] < 0 ? 1 : 0);
                double fx, fy, depth;
                if (!fviews[f].project(view.vp + dir, fx, fy, depth)) continue;
                int ix = std::max(0, std::min(fr - 1, static_cast<int>(fx * fr)));
                int iy = std::max(0, std::min(fr - 1, static_cast<int>((1.0 - fy) * fr)));
                const Frame& src = faces[f];
                size_t si = static_cast<size_t>(iy) * fr + ix,
                       di = static_cast<size_t>(row) * xres + x;
                for (int k = 0; k < 3; ++k) {
                    out.color[3 * di + k] = src.color[3 * si + k];
                    out.normal[3 * di + k] = src.normal[3 * si + k];
                    out.albedo[3 * di + k] = src.albedo[3 * si + k];
                }
                out.depth[di] = src.depth[si];
                out.id[di] = src.id[si];
            }
        return out;
    }
};

Renderer::Renderer(const Scene& scene, const LightSet& lights, const View& view, int xres, int yres,
                   const RenderOptions& opt)
    : impl_(new Impl(scene, lights, view, xres, yres, opt, stats_)) {
    impl_->build();
}

Renderer::~Renderer() = default;

void Renderer::render_shadow_maps() {
    impl_->render_shadow_maps();
}
void Renderer::render_environment_maps() {
    if (impl_->opt.reflections) impl_->render_environment_maps();
}
Frame Renderer::render() {
    return impl_->render();
}

} // namespace snap
} // namespace rt
