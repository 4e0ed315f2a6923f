// raster.cpp: draws the preview with OpenGL 4.5: one shaded pass into a floating-point G-buffer,
// shadow maps per source, planar mirrors by a reflected pass, cube environment maps.
#include "snapshot/raster_impl.h"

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
    return is_transparent(s.mat);
}

bool is_transparent(const Material* m) {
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

GLuint make_texture_array(GLenum target, GLenum format, int res, int layers) {
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(target, t);
    glTexStorage3D(target, 1, format, res, res, layers);
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (format == GL_DEPTH_COMPONENT32F) {
        glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    }
    return t;
}

void attach_renderbuffer(GLuint rb, GLenum format, GLenum attachment, int w, int h) {
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
}

Frame Rasterizer::Impl::render() {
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
            size_t si = static_cast<size_t>(iy) * fr + ix, di = static_cast<size_t>(row) * xres + x;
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

Rasterizer::Rasterizer(const Scene& scene, const LightSet& lights, const View& view, int xres,
                       int yres, const RasterOptions& opt, const Placements* placed)
    : impl_(new Impl(scene, lights, view, xres, yres, opt, stats_)) {
    impl_->placed = placed;
    impl_->build();
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::render_shadow_maps() {
    impl_->render_shadow_maps();
}
void Rasterizer::render_environment_maps() {
    if (impl_->opt.reflections) impl_->render_environment_maps();
}
Frame Rasterizer::render() {
    return impl_->render();
}

} // namespace snap
} // namespace rt
