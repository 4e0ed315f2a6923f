// raster_shadows.cpp: shadow maps: cube maps for point and area sources, cascades fitted to
// what the view sees for distant ones.
#include "snapshot/raster_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rt {
namespace snap {

GLuint Rasterizer::Impl::make_depth_cube_array(int res, int cubes) {
    return make_texture_array(GL_TEXTURE_CUBE_MAP_ARRAY, GL_DEPTH_COMPONENT32F, res, 6 * cubes);
}

GLuint Rasterizer::Impl::make_depth_2d_array(int res, int layers) {
    return make_texture_array(GL_TEXTURE_2D_ARRAY, GL_DEPTH_COMPONENT32F, res, layers);
}

// Casters drawn a second time as 3-pixel-wide outlines: the map's occluders grow by a texel,
// so light cannot leak through the seams where a closed room's walls meet (a caster's edge is
// otherwise covered only where texel centres fall inside it). Not the instanced files': their
// models are mostly closed meshes of triangles much smaller than a texel, which the outlines
// turn into solid occluders (1000 placements of 100k triangles: -69% in mean against qsrpict;
// 40 of them at 256x256: -8.1% with, -0.08% without), and their outlines cost more than all
// the other passes together.
void Rasterizer::Impl::draw_casters() {
    for (int k = 0; k < 2; ++k) {
        if (k && !has_curved()) break;
        glUseProgram(shadow[k].id);
        for (int pass = 0; pass < 2; ++pass) {
            glPolygonMode(GL_FRONT_AND_BACK, pass ? GL_LINE : GL_FILL);
            glLineWidth(pass ? 3.0f : 1.0f);
            placements_drawn = pass == 0;
            draw_range(shadow[k], k ? Mesh::OpaqueCurved : Mesh::OpaqueFlat);
            draw_range(shadow[k], k ? Mesh::TransparentCurved : Mesh::TransparentFlat);
        }
        placements_drawn = true;
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glLineWidth(1.0f);
}

// Shadow-pass uniforms go to both shadow programs.
void Rasterizer::Impl::shadow_uniform1i(const char* n, int v) {
    for (auto& p : shadow)
        if (p.id) glProgramUniform1i(p.id, p[n], v);
}

void Rasterizer::Impl::shadow_uniform1f(const char* n, float v) {
    for (auto& p : shadow)
        if (p.id) glProgramUniform1f(p.id, p[n], v);
}

void Rasterizer::Impl::shadow_uniform3f(const char* n, float x, float y, float z) {
    for (auto& p : shadow)
        if (p.id) glProgramUniform3f(p.id, p[n], x, y, z);
}

void Rasterizer::Impl::shadow_matrix(const Mat4& m) {
    cull = m;
    float f[16];
    for (int i = 0; i < 16; ++i)
        f[i] = static_cast<float>(m[i]);
    for (auto& p : shadow)
        if (p.id) glProgramUniformMatrix4fv(p.id, p["u_proj"], 1, GL_TRUE, f);
}

// Eye-relative positions of what the view sees, from a small depth-only render: where the
// distant sources' shadow cascades must be sharp.
std::vector<Vec3> Rasterizer::Impl::visible_points() {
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
    attach_renderbuffer(r, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT, w, h);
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
            draw_range(depth[k], k ? Mesh::OpaqueCurved : Mesh::OpaqueFlat);
            draw_range(depth[k], k ? Mesh::TransparentCurved : Mesh::TransparentFlat);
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

// An orthographic camera along -dir (the way the light travels) over the light-space box
// [x0,x1] x [y0,y1] (along h, v), from t0 to t1 along the travel direction.
Rasterizer::Impl::CascadeGpu Rasterizer::Impl::render_cascade(const Light& L, int layer, double x0,
                                                              double x1, double y0, double y1,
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
    shadow_uniform3f("u_dir", static_cast<float>(lv.dir_unit.x), static_cast<float>(lv.dir_unit.y),
                     static_cast<float>(lv.dir_unit.z));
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

void Rasterizer::Impl::render_shadow_maps() {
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
                cascades.push_back(render_cascade(L, dir_layer++, std::max(xlo, x0 - mx),
                                                  std::min(xhi, x1 + mx), std::max(ylo, y0 - my),
                                                  std::min(yhi, y1 + my), tlo - pad,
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

} // namespace snap
} // namespace rt
