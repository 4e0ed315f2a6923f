// raster_passes.cpp: one view's passes: depth, the shaded G-buffer, the background, transparent
// surfaces, and reading the targets back.
#include "snapshot/raster_impl.h"

#include "rtrace_core/error.h"
#include <algorithm>
#include <cmath>
#include <cstring>

namespace rt {
namespace snap {

// Range k of the scene's own geometry, then (flat ranges) every group of instances and meshes
// over its placements; `p` is the program in use.
void Rasterizer::Impl::draw_range(Prog& p, int k) {
    if (instanced()) glUniform1i(p["u_inst"], 0);
    if (world_drawn && mesh.count(k))
        glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.count(k)), GL_UNSIGNED_INT,
                       reinterpret_cast<void*>(mesh.start[k] * sizeof(uint32_t)));
    if (!placements_drawn || (k != Mesh::OpaqueFlat && k != Mesh::TransparentFlat)) return;
    const int r = k == Mesh::OpaqueFlat ? 0 : 1;
    // Each run of placements the pass can see, one instanced draw (llvmpipe shades every vertex
    // of a draw, even of triangles it then clips away whole).
    for (const GroupDraw& g : group_draws) {
        if (!g.count[r]) continue;
        int i = g.first_inst;
        const int end = g.first_inst + g.insts;
        while (i < end) {
            while (i < end && !in_frustum(i))
                ++i;
            int j = i;
            while (j < end && in_frustum(j))
                ++j;
            if (j > i) {
                glUniform1i(p["u_inst"], i);
                glDrawElementsInstanced(
                    GL_TRIANGLES, static_cast<GLsizei>(g.count[r]), GL_UNSIGNED_INT,
                    reinterpret_cast<void*>(g.start[r] * sizeof(uint32_t)), j - i);
            }
            i = j;
        }
    }
}

// Whether placement i's bounds may show through the current pass's clip matrix: not when all
// eight corners lie beyond one side of the frustum (or behind the eye).
bool Rasterizer::Impl::in_frustum(int i) const {
    const auto& b = inst_bounds[static_cast<size_t>(i)];
    int out[5] = {0, 0, 0, 0, 0};
    for (int c = 0; c < 8; ++c) {
        const double q[4] = {(c & 1) ? b[1].x : b[0].x, (c & 2) ? b[1].y : b[0].y,
                             (c & 4) ? b[1].z : b[0].z, 1};
        double x = 0, y = 0, w = 0;
        for (int j = 0; j < 4; ++j) {
            x += cull[j] * q[j];
            y += cull[4 + j] * q[j];
            w += cull[12 + j] * q[j];
        }
        out[0] += x < -w;
        out[1] += x > w;
        out[2] += y < -w;
        out[3] += y > w;
        out[4] += w <= 0;
    }
    for (int n : out)
        if (n == 8) return false;
    return true;
}

void Rasterizer::Impl::set_depth_uniforms(Prog& p, const PassSetup& s) {
    glUseProgram(p.id);
    cull = mul(s.cam.m, s.model);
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

void Rasterizer::Impl::set_main_uniforms(Prog& p, const PassSetup& s) {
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

void Rasterizer::Impl::draw_background(const PassSetup& s) {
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

void Rasterizer::Impl::bind_textures() {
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
void Rasterizer::Impl::draw_passes(const PassSetup& s, bool gbuffer) {
    bind_textures();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glEnable(GL_CLIP_DISTANCE0);
    glEnable(GL_CLIP_DISTANCE1);
    static const GLenum all[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                  GL_COLOR_ATTACHMENT3};
    static const GLenum gb_only[4] = {GL_NONE, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                      GL_COLOR_ATTACHMENT3};
    static const GLenum none[1] = {GL_NONE};
    const int nk = has_curved() ? 2 : 1;
    const int opaque[2] = {Mesh::OpaqueFlat, Mesh::OpaqueCurved};
    const int clear[2] = {Mesh::TransparentFlat, Mesh::TransparentCurved};
    // Depth first, then shade each pixel once: polygons with GL_EQUAL on the same invariant
    // positions, curved surfaces with GL_GEQUAL on their exact depth raised by 1e-6.
    // Instances and meshes skip the pre-pass: their triangles are mostly smaller than a pixel, so
    // they cost a pass over every vertex and save little shading; they are shaded last with
    // GL_GEQUAL, over what the scene's own surfaces left (a tie goes to the placement, as the
    // pre-pass and GL_EQUAL gave it: coplanar floors and plates otherwise fight).
    glDrawBuffers(1, none);
    placements_drawn = false;
    for (int k = 0; k < nk; ++k) {
        set_depth_uniforms(depth[k], s);
        draw_range(depth[k], opaque[k]);
    }
    glDrawBuffers(gbuffer ? gbuffer_attachments() : 1, all);
    glDepthMask(GL_FALSE);
    for (int k = 0; k < nk; ++k) {
        set_main_uniforms(main[k], s);
        glUniform1f(main[k]["u_depth_scale"], 1.000001f);
        glDepthFunc(k ? GL_GEQUAL : GL_EQUAL);
        draw_range(main[k], opaque[k]);
        if (k == 0 && instanced()) {
            // Before the curved surfaces, which win their near ties against flat ones.
            placements_drawn = true;
            world_drawn = false;
            glDepthMask(GL_TRUE);
            glDepthFunc(GL_GEQUAL);
            draw_range(main[0], Mesh::OpaqueFlat);
            glDepthMask(GL_FALSE);
            world_drawn = true;
            placements_drawn = false;
        }
    }
    placements_drawn = true;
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
            draw_range(trans[k], clear[k]);
        }
        // Mesa checks the dual-source factors against the draw buffers even with blending off.
        glBlendFunc(GL_ONE, GL_ZERO);
        glDisable(GL_BLEND);
        glDepthMask(GL_TRUE);
        if (gbuffer) {
            glDrawBuffers(gbuffer_attachments(), gb_only);
            for (int k = 0; k < nk; ++k) {
                set_main_uniforms(main[k], s);
                draw_range(main[k], clear[k]);
            }
        }
    }
    glDisable(GL_CLIP_DISTANCE0);
    glDisable(GL_CLIP_DISTANCE1);
}

void Rasterizer::Impl::ensure_fbo(int w, int h) {
    if (fbo && fbo_w == w && fbo_h == h) return;
    if (!fbo) {
        glGenFramebuffers(1, &fbo);
        glGenRenderbuffers(5, rb);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    for (int i = 0; i < gbuffer_attachments(); ++i)
        attach_renderbuffer(rb[i], GL_RGBA32F, GL_COLOR_ATTACHMENT0 + i, w, h);
    attach_renderbuffer(rb[4], GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT, w, h);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error(ErrorKind::System, "cannot make a " + std::to_string(w) + "x" +
                                           std::to_string(h) + " floating-point G-buffer");
    fbo_w = w;
    fbo_h = h;
}

double Rasterizer::Impl::near_plane(const View& v) const {
    if (v.vfore > kFtiny) return v.vfore;
    return std::max(scene_far * 1e-7, 1e-30);
}

Rasterizer::Impl::PassSetup Rasterizer::Impl::main_setup(const View& v, int w, int h, int zmode) {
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

void Rasterizer::Impl::read_attachment(int i, int w, int h, std::vector<float>& rgba) {
    rgba.resize(4 * static_cast<size_t>(w) * h);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + i);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
}

Frame Rasterizer::Impl::render_view(const View& v, int w, int h, int zmode) {
    ensure_fbo(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    static const GLenum all[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                                  GL_COLOR_ATTACHMENT3};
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
    unpack(2, f.albedo, [&](size_t i, float id) { f.id[i] = static_cast<uint32_t>(id + 0.5f); });
    if (!planar_reflectors.empty()) read_attachment(3, w, h, refl);
    if (!planar_reflectors.empty()) add_mirror_images(v, s, f, refl);
    return f;
}

} // namespace snap
} // namespace rt
