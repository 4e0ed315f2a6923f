// raster_impl.h: what the rasterizer's files share: the std430 layouts of the shader structs, the
// camera maths, and Rasterizer::Impl, whose parts live in raster_upload.cpp (the scene on the GPU),
// raster_shadows.cpp, raster_reflections.cpp (mirrors, environment maps), raster_passes.cpp.
#pragma once
#include "snapshot/gl_context.h"
#include "snapshot/raster.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace rt {
namespace snap {

using Mat4 = std::array<double, 16>; // row-major

inline Mat4 identity() {
    return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

inline Mat4 mul(const Mat4& a, const Mat4& b) {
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

inline void upload(GLint loc, const Mat4& m) {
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
inline Camera make_camera(const View& v, const Vec3& pos, int w, int h, double near, double far) {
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

inline View face_view(int f) {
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
// One placement: rows of its transform from the file's coordinates (about its centre) to
// eye-relative ones; misc: first shading record, first G-buffer id.
struct InstGpu {
    float row[3][4];
    int32_t misc[4];
};

inline void set4(float* d, double a, double b, double c, double e) {
    d[0] = static_cast<float>(a);
    d[1] = static_cast<float>(b);
    d[2] = static_cast<float>(c);
    d[3] = static_cast<float>(e);
}

// A texture array of `layers` res x res images (6 a cube in a cube map array), filtered linearly
// and clamped at the edges; a depth format compares with a reference, for shadow lookups.
GLuint make_texture_array(GLenum target, GLenum format, int res, int layers);
// Storage of `format` for renderbuffer rb, attached to the bound frame buffer at `attachment`.
void attach_renderbuffer(GLuint rb, GLenum format, GLenum attachment, int w, int h);

struct Rasterizer::Impl {
    const Scene& scene;
    const LightSet& lightset;
    View view;
    int xres, yres;
    RasterOptions opt;
    RasterStats& stats;
    Vec3 vp; // world position of the eye-relative origin

    Mesh mesh;
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLuint ssbo[6] = {0, 0, 0, 0, 0, 0}; // binding 5: the placements (InstGpu)
    // Instances and meshes: each group's (file, modifier) index ranges, opaque and transparent,
    // drawn over its placements, insts[first_inst, first_inst + insts).
    const Placements* placed = nullptr;
    struct GroupDraw {
        size_t start[2] = {0, 0}, count[2] = {0, 0};
        int first_inst = 0, insts = 0;
    };
    std::vector<GroupDraw> group_draws;
    // Eye-relative bounds of each placement (indexed as insts, [0] unused), and the clip matrix
    // of the pass being drawn: placements wholly outside its frustum are not drawn.
    std::vector<std::array<Vec3, 2>> inst_bounds;
    Mat4 cull = identity();
    // What draw_range draws: the scene's own geometry, the placements of instances and meshes.
    bool world_drawn = true, placements_drawn = true;
    bool instanced() const { return !group_draws.empty(); }
    // [0]: polygons (fixed-function depth), [1]: curved surfaces (exact depth per pixel).
    Prog depth[2], main[2], trans[2], shadow[2], bg;
    GLuint cube_shadow = 0, dir_shadow = 0, env = 0;
    int cube_res = 1;
    std::vector<LightGpu> light_gpu;
    std::vector<int> env_surfaces;      // surface of each environment map layer
    std::vector<int> planar_reflectors; // surfaces
    std::vector<SurfGpu> surf_gpu;
    std::vector<InstGpu> inst_gpu; // until uploaded
    double scene_far = 1;          // farthest scene point from the eye
    Vec3 scene_lo, scene_hi;       // eye-relative bounds

    // Frame buffers: the G-buffer target, the mirror target, the cube-face targets.
    GLuint fbo = 0, rb[5] = {0, 0, 0, 0, 0};
    // Colour attachments of the G-buffer target: colour, normal + depth, albedo + id, and the
    // weight of the planar mirror images only when the scene has planar reflectors.
    int gbuffer_attachments() const { return planar_reflectors.empty() ? 3 : 4; }
    int fbo_w = 0, fbo_h = 0;
    GLuint mfbo = 0, mrb[2] = {0, 0};
    int mfbo_w = 0, mfbo_h = 0;
    GLuint sfbo = 0, efbo = 0, erb = 0;

    Impl(const Scene& s, const LightSet& l, const View& v, int x, int y, const RasterOptions& o,
         RasterStats& st)
        : scene(s), lightset(l), view(v), xres(x), yres(y), opt(o), stats(st), vp(v.vp) {}

    ~Impl() {
        GLuint rbs[] = {rb[0], rb[1], rb[2], rb[3], rb[4], mrb[0], mrb[1], erb};
        glDeleteRenderbuffers(8, rbs);
        GLuint fbos[] = {fbo, mfbo, sfbo, efbo};
        glDeleteFramebuffers(4, fbos);
        GLuint tex[] = {cube_shadow, dir_shadow, env};
        glDeleteTextures(3, tex);
        glDeleteBuffers(6, ssbo);
        GLuint bufs[] = {vbo, ebo};
        glDeleteBuffers(2, bufs);
        glDeleteVertexArrays(1, &vao);
        for (int k = 0; k < 2; ++k)
            for (GLuint p : {depth[k].id, main[k].id, trans[k].id, shadow[k].id})
                if (p) glDeleteProgram(p);
        if (bg.id) glDeleteProgram(bg.id);
    }

    bool has_curved() const { return main[1].id != 0; }

    struct CascadeGpu {
        float m[16]; // column-major
        float p[4];
    };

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

    // raster_upload.cpp: the scene tessellated and uploaded, the shader programs
    void build();
    std::string shader_features() const;
    void upload_ssbo(int binding, const void* data, size_t bytes);
    int face_resolution() const;
    void build_surfaces();
    void build_placed(std::vector<MeshVertex>& verts, std::vector<uint32_t>& index);
    void build_lights();

    // raster_shadows.cpp: shadow maps
    GLuint make_depth_cube_array(int res, int cubes);
    GLuint make_depth_2d_array(int res, int layers);
    void draw_casters();
    void shadow_uniform1i(const char* n, int v);
    void shadow_uniform1f(const char* n, float v);
    void shadow_uniform3f(const char* n, float x, float y, float z);
    void shadow_matrix(const Mat4& m);
    std::vector<Vec3> visible_points();
    CascadeGpu render_cascade(const Light& L, int layer, double x0, double x1, double y0, double y1,
                              double t0, double t1);
    void render_shadow_maps();

    // raster_reflections.cpp: planar mirrors and cube environment maps
    GLuint make_env_array(int res, int cubes);
    void ensure_mirror_fbo(int w, int h);
    void add_mirror_images(const View& v, const PassSetup& base, Frame& f,
                           const std::vector<float>& refl);
    void render_environment_maps();

    // raster_passes.cpp: the depth, shaded, background and transparent passes of one view
    void draw_range(Prog& p, int k);
    bool in_frustum(int inst) const;
    void set_depth_uniforms(Prog& p, const PassSetup& s);
    void set_main_uniforms(Prog& p, const PassSetup& s);
    void draw_background(const PassSetup& s);
    void bind_textures();
    void draw_passes(const PassSetup& s, bool gbuffer);
    void ensure_fbo(int w, int h);
    double near_plane(const View& v) const;
    PassSetup main_setup(const View& v, int w, int h, int zmode);
    static void read_attachment(int i, int w, int h, std::vector<float>& rgba);
    Frame render_view(const View& v, int w, int h, int zmode);

    // raster.cpp: the public class and the output view
    Frame render();
};

} // namespace snap
} // namespace rt
