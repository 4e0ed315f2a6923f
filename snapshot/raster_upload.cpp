// raster_upload.cpp: the scene on the GPU: tessellated for the view and uploaded, its surfaces
// and light sources as shader storage, and the shader programs compiled with the features it uses.
#include "snapshot/raster_impl.h"
#include "snapshot/pattern_mean.h"

#include "snapshot/shaders.h"
#include <algorithm>
#include <cmath>
#include <cstring>

namespace rt {
namespace snap {

void Rasterizer::Impl::build() {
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
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, mesh.index.size() * sizeof(uint32_t), mesh.index.data(),
                 GL_STATIC_DRAW);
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
    bool transparent = mesh.count(Mesh::TransparentFlat) + mesh.count(Mesh::TransparentCurved) > 0;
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
            trans[k].id =
                program("transparent" + tag, head + "#define TRANSPARENT 1\n" +
                                                 shaders::kFragmentCommon + shaders::kMainFragment);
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
        bg.id =
            build_program("background", shaders::kBackgroundVertex, shaders::kBackgroundFragment);

    // Placeholder textures so every sampler is complete even when a scene has no use for it.
    cube_shadow = make_depth_cube_array(1, 1);
    dir_shadow = make_depth_2d_array(1, 1);
    env = make_env_array(1, 1);
    check_gl("setting up the scene");
}

// "Leave out what a scene does not need": the shading code is compiled with only the
// features the scene uses (llvmpipe takes about 0.5 s of CPU to compile the whole of it the
// first time; Mesa's shader cache keeps each variant for later runs).
std::string Rasterizer::Impl::shader_features() const {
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
        rough |=
            (m.type == MatType::Plastic || m.type == MatType::Metal || m.type == MatType::Trans) &&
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

void Rasterizer::Impl::upload_ssbo(int binding, const void* data, size_t bytes) {
    static const float zero[16] = {0};
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, ssbo[binding]);
    glBufferData(GL_SHADER_STORAGE_BUFFER, bytes ? bytes : sizeof(zero), bytes ? data : zero,
                 GL_DYNAMIC_DRAW);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, ssbo[binding]);
}

int Rasterizer::Impl::face_resolution() const {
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

void Rasterizer::Impl::build_surfaces() {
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
        // Patterns at their mean over the surface (emitters too: a patterned sky or luminaire).
        const Color col = m.color * pattern_mean(scene, s);
        set4(g.color, col.r, col.g, col.b, m.spec);
        set4(g.mat, m.rough * m.rough, m.trans, m.tspec, m.rindex);
        set4(g.spot, 0, 0, 0, -2);
        if (m.type == MatType::Spotlight) {
            Vec3 a = normalized(m.spot_dir);
            set4(g.spot, a.x, a.y, a.z, std::cos(m.spot_angle * kPi / 360));
        }
        if (kind != shaders::kEmitter) set4(g.albedo, col.r, col.g, col.b, g.albedo[3]);
        g.flags[0] = shape;
        g.flags[1] = kind;
        g.flags[2] = env_layer;
        g.flags[3] = bits;
        surf_gpu[s.index] = g;
    }
    stats.mirrors = static_cast<int>(planar_reflectors.size());
    stats.env_maps = static_cast<int>(env_surfaces.size());
}

void Rasterizer::Impl::build_lights() {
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

} // namespace snap
} // namespace rt
