// gl_context.h: a headless OpenGL 4.5 core context through OSMesa, and the few GL helpers we share.
#pragma once
#include <string>

// libOSMesa exports nearly the whole GL dispatch table (GL 4.5 on llvmpipe), so glcorearb.h's
// prototypes link directly against it; the few entry points it does not export are fetched with
// OSMesaGetProcAddress (gl_clip_control below). No loader library is needed.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

namespace rt {
namespace snap {

// Owns an OSMesa context made current on construction. Throws rt::Error (system error, exit 2)
// when no GL 4.5 core context can be had, naming what was asked for and what the driver is.
class GlContext {
  public:
    GlContext();
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;
    const std::string& renderer() const { return renderer_; }
    // Moves the context between threads: release() on the thread where it is current, then
    // make_current() on the one that will use it (or destroy it) next.
    void release();
    void make_current();
    const std::string& version() const { return version_; }

  private:
    void* ctx_ = nullptr;
    unsigned char pixel_[4] = {0, 0, 0, 0}; // OSMesa wants a colour buffer; we draw into FBOs
    std::string renderer_, version_;
};

// glClipControl (GL 4.5), which libOSMesa does not export; throws rt::Error when missing.
void gl_clip_control(GLenum origin, GLenum depth);

// Compiles and links a program; throws rt::Error (internal, exit 3) with the driver's log.
GLuint build_program(const std::string& name, const std::string& vertex,
                     const std::string& fragment);
// The same in two steps, for a vertex stage shared by several programs (Mesa preprocesses and
// hashes a shader's source on every compile, even when its cache has the result).
GLuint compile_shader(const std::string& name, GLenum kind, const std::string& source);
GLuint link_program(const std::string& name, GLuint vertex, GLuint fragment);
// Throws rt::Error (system) when GL reports an error, naming `where`.
void check_gl(const char* where);

} // namespace snap
} // namespace rt
