// gl_context.cpp: OSMesa context creation with a clear error when the driver cannot give GL 4.5
// core.
#include "snapshot/gl_context.h"

#include "rtrace_core/error.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace rt {
namespace snap {

GlContext::GlContext() {
    const int attrs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
    OSMesaContext c = OSMesaCreateContextAttribs(attrs, nullptr);
    if (!c) {
        const char* drv = std::getenv("GALLIUM_DRIVER");
        throw Error(ErrorKind::System,
                    std::string("cannot create an OpenGL 4.5 core context with OSMesa") +
                        (drv ? std::string(" (GALLIUM_DRIVER=") + drv + ")" : std::string()) +
                        ": the driver does not offer it (llvmpipe does; softpipe does not)");
    }
    ctx_ = c;
    if (!OSMesaMakeCurrent(c, pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
        OSMesaDestroyContext(c);
        ctx_ = nullptr;
        throw Error(ErrorKind::System, "cannot make the OSMesa context current");
    }
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    renderer_ = r ? r : "?";
    version_ = v ? v : "?";
}

void GlContext::release() {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
}

void GlContext::make_current() {
    if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), pixel_, GL_UNSIGNED_BYTE, 1, 1))
        throw Error(ErrorKind::System, "cannot make the OSMesa context current");
}

GlContext::~GlContext() {
    if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void gl_clip_control(GLenum origin, GLenum depth) {
    using Fn = void (*)(GLenum, GLenum);
    auto fn = reinterpret_cast<Fn>(OSMesaGetProcAddress("glClipControl"));
    if (!fn) throw Error(ErrorKind::System, "the GL driver has no glClipControl (GL 4.5)");
    fn(origin, depth);
}

namespace {

// Whether a shader's compile or a program's link (status) failed; log gets the driver's log.
template <class GetIv, class GetLog>
bool failed(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, std::string& log) {
    GLint ok = 0;
    get_iv(object, status, &ok);
    if (ok) return false;
    GLint n = 0;
    get_iv(object, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> text(static_cast<size_t>(n) + 1);
    get_log(object, n, nullptr, text.data());
    log = text.data();
    return true;
}

} // namespace

GLuint compile_shader(const std::string& name, GLenum kind, const std::string& src) {
    GLuint sh = glCreateShader(kind);
    const char* p = src.c_str();
    glShaderSource(sh, 1, &p, nullptr);
    glCompileShader(sh);
    std::string log;
    if (failed(sh, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, log)) {
        glDeleteShader(sh);
        throw Error(ErrorKind::Internal,
                    "shader " + name + (kind == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                        " does not compile: " + log);
    }
    return sh;
}

GLuint link_program(const std::string& name, GLuint vs, GLuint fs) {
    GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glDetachShader(prog, vs);
    glDetachShader(prog, fs);
    std::string log;
    if (failed(prog, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, log)) {
        glDeleteProgram(prog);
        throw Error(ErrorKind::Internal, "shader " + name + " does not link: " + log);
    }
    return prog;
}

GLuint build_program(const std::string& name, const std::string& vertex,
                     const std::string& fragment) {
    GLuint vs = compile_shader(name, GL_VERTEX_SHADER, vertex);
    GLuint fs = 0;
    try {
        fs = compile_shader(name, GL_FRAGMENT_SHADER, fragment);
        GLuint prog = link_program(name, vs, fs);
        glDeleteShader(vs);
        glDeleteShader(fs);
        return prog;
    } catch (...) {
        glDeleteShader(vs);
        if (fs) glDeleteShader(fs);
        throw;
    }
}

void check_gl(const char* where) {
    GLenum e = glGetError();
    if (e == GL_NO_ERROR) return;
    if (e == GL_OUT_OF_MEMORY)
        throw Error(ErrorKind::System, std::string("out of GL memory in ") + where);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "0x%04x", e);
    throw Error(ErrorKind::Internal, std::string("GL error ") + buf + " in " + where);
}

} // namespace snap
} // namespace rt
