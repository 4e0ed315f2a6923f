// raster_upload.cpp: the scene on the GPU: tessellated for the view and uploaded, its surfaces
// and light sources as shader storage, and the shader programs compiled with the features it uses.
#include "snapshot/raster_impl.h"
#include "snapshot/pattern_mean.h"
#include "rtrace_core/instance.h"
#include "snapshot/placed.h"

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
    // Instances and meshes after the scene's own: each file's vertices once, each group's
    // index ranges into them, one shading record per file surface and group.
    build_surfaces();
    std::vector<MeshVertex> verts = std::move(mesh.verts);
    std::vector<uint32_t> index = std::move(mesh.index);
    if (placed && !placed->list.empty()) build_placed(verts, index);

    gl_clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, verts.size() * sizeof(MeshVertex), verts.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, index.size() * sizeof(uint32_t), index.data(),
                 GL_STATIC_DRAW);
    verts = {};
    index = {};
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<void*>(offsetof(MeshVertex, p)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<void*>(offsetof(MeshVertex, n)));
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(MeshVertex),
                           reinterpret_cast<void*>(offsetof(MeshVertex, surf)));

    build_lights();
    glGenBuffers(6, ssbo);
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
    upload_ssbo(5, inst_gpu.data(), inst_gpu.size() * sizeof(InstGpu));
    inst_gpu = {};

    bool curved = mesh.count(Mesh::OpaqueCurved) + mesh.count(Mesh::TransparentCurved) > 0;
    bool transparent = mesh.count(Mesh::TransparentFlat) + mesh.count(Mesh::TransparentCurved) > 0;
    for (const GroupDraw& g : group_draws)
        transparent |= g.count[1] > 0;
    const std::string features = shader_features();
    GLuint vs =
        compile_shader("vertex", GL_VERTEX_SHADER,
                       std::string(shaders::kCommon) +
                           (instanced() ? "#define INSTANCED 1\n" : "") + shaders::kMainVertex);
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
    std::vector<const Material*> drawn;
    for (const auto& srf : scene.surfaces)
        drawn.push_back(srf.mat);
    if (placed)
        for (const PlacedGroup& g : placed->groups) {
            if (g.mod) {
                drawn.push_back(g.mod);
                continue;
            }
            for (const Surface& srf : placed->files[static_cast<size_t>(g.file)].flat)
                if (srf.mat && (drawn.empty() || drawn.back() != srf.mat)) drawn.push_back(srf.mat);
        }
    for (const Material* dm : drawn) {
        if (!visible_material(*dm)) continue;
        const Material& m = shading_material(dm);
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
    add(instanced(), "INSTANCED");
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

namespace {

// A surface's shading record from the material it is drawn with (`drawn`, null: nothing) and
// its patterns' mean colour: kind, colours and the shadow and specular bits; the shape, the
// reflections and kFlat are the caller's.
SurfGpu material_record(const Material* drawn, const Color& pattern) {
    SurfGpu g{};
    if (!drawn) return g;
    const Material& m = shading_material(drawn);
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
    if (!visible_material(*drawn) || m.type == MatType::Glass ||
        (m.type == MatType::Trans && m.rough <= kFtiny && m.tspec > kFtiny) ||
        m.type == MatType::Interface)
        bits |= shaders::kNoShadow;
    if (pure_specular(m)) bits |= shaders::kPure;
    // Patterns at their mean over the surface (emitters too: a patterned sky or luminaire).
    const Color col = m.color * pattern;
    set4(g.color, col.r, col.g, col.b, m.spec);
    set4(g.mat, m.rough * m.rough, m.trans, m.tspec, m.rindex);
    set4(g.spot, 0, 0, 0, -2);
    if (m.type == MatType::Spotlight) {
        Vec3 a = normalized(m.spot_dir);
        set4(g.spot, a.x, a.y, a.z, std::cos(m.spot_angle * kPi / 360));
    }
    if (kind != shaders::kEmitter) set4(g.albedo, col.r, col.g, col.b, 0);
    g.flags[1] = kind;
    g.flags[2] = -1;
    g.flags[3] = bits;
    return g;
}

} // namespace

void Rasterizer::Impl::build_surfaces() {
    surf_gpu.resize(scene.surfaces.size());
    int nplanar = 0;
    for (const auto& s : scene.surfaces) {
        SurfGpu g = material_record(s.mat, pattern_mean(scene, s));
        const Material& m = shading_material(s);
        int& bits = g.flags[3];
        bool pure = pure_specular(m);
        if (s.is_flat()) bits |= shaders::kFlat;
        bool reflector = (pure || m.type == MatType::Glass) && opt.reflections;
        if (reflector && s.is_flat() && nplanar < opt.max_mirrors) {
            bits |= shaders::kPlanarReflector;
            planar_reflectors.push_back(s.index);
            ++nplanar;
        }
        if (reflector && pure && !s.is_flat() &&
            static_cast<int>(env_surfaces.size()) < opt.max_env_maps) {
            g.flags[2] = static_cast<int>(env_surfaces.size());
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
        g.flags[0] = shape;
        surf_gpu[s.index] = g;
    }
    stats.mirrors = static_cast<int>(planar_reflectors.size());
    stats.env_maps = static_cast<int>(env_surfaces.size());
}

// Instanced drawing (issue 15): each file's flat surfaces are tessellated once, about the file's
// centre, and appended to the scene's vertices; each group (file, replacing modifier) gets its
// shading records and the index ranges of the surfaces it draws, and each placement one InstGpu
// (its transform and where its records and ids start). Insts[0] is the scene's own geometry.
void Rasterizer::Impl::build_placed(std::vector<MeshVertex>& verts, std::vector<uint32_t>& index) {
    const Placements& pl = *placed;
    InstGpu world{};
    for (int i = 0; i < 3; ++i)
        world.row[i][i] = 1;
    world.misc[1] = 1; // ids: surface index + 1
    inst_gpu.push_back(world);
    inst_bounds.push_back({Vec3(-kHuge, -kHuge, -kHuge), Vec3(kHuge, kHuge, kHuge)});
    // Each file's vertices, and where each of its surfaces' triangles lie in `local`.
    std::vector<size_t> vbase(pl.files.size());
    std::vector<std::vector<uint32_t>> local(pl.files.size());
    std::vector<std::vector<size_t>> first(pl.files.size());
    for (size_t f = 0; f < pl.files.size(); ++f) {
        const PlacedFile& file = pl.files[f];
        TessOptions to;
        to.origin = file.centre;
        Mesh m;
        first[f].reserve(file.flat.size() + 1);
        for (const Surface& s : file.flat) {
            first[f].push_back(m.index.size());
            tessellate_surface(s, to, m);
        }
        first[f].push_back(m.index.size());
        vbase[f] = verts.size();
        verts.insert(verts.end(), m.verts.begin(), m.verts.end());
        local[f] = std::move(m.index);
    }
    stats.placed_files = static_cast<int>(pl.files.size());
    for (const PlacedGroup& g : pl.groups) {
        const PlacedFile& file = pl.files[static_cast<size_t>(g.file)];
        const size_t f = static_cast<size_t>(g.file);
        const int record_base = static_cast<int>(surf_gpu.size());
        GroupDraw d;
        std::vector<uint32_t> clear; // transparent surfaces, after the opaque ones
        d.start[0] = index.size();
        for (const Surface& s : file.flat) {
            const Material* m = g.material(s);
            Color pattern(1, 1, 1);
            if (m && m->pattern) {
                // Inside an instance its own materials' patterns run in its coordinates, as in
                // stock; a replacing modifier's are the world's (at its first placement).
                if (g.mod) {
                    Surface w = moved_surface(s, pl.list[static_cast<size_t>(g.placements[0])].xf);
                    w.mat = m;
                    pattern = pattern_mean(scene, w);
                } else {
                    pattern = pattern_mean(file.obj->scene, s);
                }
            }
            SurfGpu r = material_record(m, pattern);
            r.flags[3] |= shaders::kFlat;
            surf_gpu.push_back(r);
            if (!m || !visible_material(*m) || placed_per_copy(s, *m, opt.reflections)) continue;
            std::vector<uint32_t>& to = is_transparent(m) ? clear : index;
            const size_t i = static_cast<size_t>(s.index);
            for (size_t k = first[f][i]; k < first[f][i + 1]; ++k)
                to.push_back(static_cast<uint32_t>(vbase[f] + local[f][k]));
        }
        d.count[0] = index.size() - d.start[0];
        d.start[1] = index.size();
        index.insert(index.end(), clear.begin(), clear.end());
        d.count[1] = clear.size();
        d.first_inst = static_cast<int>(inst_gpu.size());
        d.insts = static_cast<int>(g.placements.size());
        for (int pi : g.placements) {
            const Placement& p = pl.list[static_cast<size_t>(pi)];
            InstGpu in{};
            const Vec3 t = p.xf.point(file.centre) - vp; // in double, before rounding
            const Vec3 cols[3] = {p.xf.vector(Vec3(1, 0, 0)), p.xf.vector(Vec3(0, 1, 0)),
                                  p.xf.vector(Vec3(0, 0, 1))};
            for (int r = 0; r < 3; ++r)
                set4(in.row[r], cols[0][r], cols[1][r], cols[2][r], t[r]);
            in.misc[0] = record_base;
            in.misc[1] = static_cast<int32_t>(p.first_id);
            inst_gpu.push_back(in);
            std::array<Vec3, 2> b{Vec3(-kHuge, -kHuge, -kHuge), Vec3(kHuge, kHuge, kHuge)};
            const Vec3 &lo = file.obj->lo, &hi = file.obj->hi;
            if (lo.x <= hi.x) {
                b = {Vec3(kHuge, kHuge, kHuge), Vec3(-kHuge, -kHuge, -kHuge)};
                for (int c = 0; c < 8; ++c) {
                    const Vec3 q = p.xf.point(Vec3((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y,
                                                   (c & 4) ? hi.z : lo.z)) -
                                   vp;
                    for (int a = 0; a < 3; ++a) {
                        b[0][a] = std::min(b[0][a], q[a]);
                        b[1][a] = std::max(b[1][a], q[a]);
                    }
                }
            }
            inst_bounds.push_back(b);
        }
        stats.instanced_triangles += (d.count[0] + d.count[1]) / 3 * g.placements.size();
        group_draws.push_back(d);
    }
    stats.placements = static_cast<int>(pl.list.size());
    stats.triangles += stats.instanced_triangles;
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
