// raster_reflections.cpp: reflections: planar mirrors by a pass reflected in their plane, cube
// environment maps for curved mirror-like surfaces.
#include "snapshot/raster_impl.h"

#include "rtrace_core/error.h"
#include <algorithm>
#include <cmath>
#include <cstring>

namespace rt {
namespace snap {

GLuint Rasterizer::Impl::make_env_array(int res, int cubes) {
    return make_texture_array(GL_TEXTURE_CUBE_MAP_ARRAY, GL_RGBA32F, res, 6 * cubes);
}

void Rasterizer::Impl::ensure_mirror_fbo(int w, int h) {
    if (mfbo && mfbo_w == w && mfbo_h == h) return;
    if (!mfbo) {
        glGenFramebuffers(1, &mfbo);
        glGenRenderbuffers(2, mrb);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, mfbo);
    attach_renderbuffer(mrb[0], GL_RGBA32F, GL_COLOR_ATTACHMENT0, w, h);
    attach_renderbuffer(mrb[1], GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT, w, h);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error(ErrorKind::System, "cannot make the mirror frame buffer");
    mfbo_w = w;
    mfbo_h = h;
}

// Each planar reflector seen in the frame: the scene reflected in its plane, drawn over the
// pixels where the reflector is the visible surface, weighted by its reflectance.
void Rasterizer::Impl::add_mirror_images(const View& v, const PassSetup& base, Frame& f,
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

void Rasterizer::Impl::render_environment_maps() {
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
    attach_renderbuffer(erb, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT, res, res);
    glViewport(0, 0, res, res);
    for (size_t e = 0; e < env_surfaces.size(); ++e) {
        const Surface& s = scene.surfaces[env_surfaces[e]];
        Vec3 c = (s.type == SurfType::Sphere || s.type == SurfType::Bubble ? s.p0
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

} // namespace snap
} // namespace rt
