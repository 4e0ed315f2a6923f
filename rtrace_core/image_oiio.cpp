// image_oiio.cpp: the qsr_oiio module, loaded once on first use (image_oiio.h).
#include "rtrace_core/image_oiio.h"

#include "rtrace_core/error.h"
#include "rtrace_core/oiio/oiio_module.h"
#include "rtrace_core/plugin.h"
#include "rtrace_core/scene_lexer.h"

#include <mutex>

namespace rt {
namespace {

// The module's entry points, found once.
struct OiioModule {
    decltype(&qsr_oiio_read) read = nullptr;
    decltype(&qsr_oiio_free) free = nullptr;
    decltype(&qsr_oiio_writable) writable = nullptr;
    decltype(&qsr_oiio_write) write = nullptr;
    decltype(&qsr_oiio_push_pull) push_pull = nullptr;
    decltype(&qsr_oiio_yee) yee = nullptr;
    decltype(&qsr_oiio_open_rows) open_rows = nullptr;
    decltype(&qsr_oiio_read_rows) read_rows = nullptr;
    decltype(&qsr_oiio_close_rows) close_rows = nullptr;
    decltype(&qsr_oiio_open_write) open_write = nullptr;
    decltype(&qsr_oiio_write_rows) write_rows = nullptr;
    decltype(&qsr_oiio_close_write) close_write = nullptr;
    decltype(&qsr_oiio_abandon_write) abandon_write = nullptr;
    std::string error;
};

template <class F> void bind(void* h, F& f, const char* name) {
    f = reinterpret_cast<F>(plugin_symbol(h, name));
}

const OiioModule& loaded() {
    static OiioModule m;
    static std::once_flag once;
    std::call_once(once, [] {
        // Next to the executable (an installed layout and the build's bin/), else where it was built.
        std::string tried;
        void* h = open_plugin({executable_dir() + "/libqsr_oiio.so", std::string(QSR_OIIO_MODULE)}, tried);
        if (!h) {
            m.error = "OpenImageIO module not found (" + tried + ")";
            return;
        }
        decltype(&qsr_oiio_abi) abi = nullptr;
        bind(h, abi, "qsr_oiio_abi");
        bind(h, m.read, "qsr_oiio_read");
        bind(h, m.free, "qsr_oiio_free");
        bind(h, m.writable, "qsr_oiio_writable");
        bind(h, m.write, "qsr_oiio_write");
        bind(h, m.push_pull, "qsr_oiio_push_pull");
        bind(h, m.yee, "qsr_oiio_yee");
        bind(h, m.open_rows, "qsr_oiio_open_rows");
        bind(h, m.read_rows, "qsr_oiio_read_rows");
        bind(h, m.close_rows, "qsr_oiio_close_rows");
        bind(h, m.open_write, "qsr_oiio_open_write");
        bind(h, m.write_rows, "qsr_oiio_write_rows");
        bind(h, m.close_write, "qsr_oiio_close_write");
        bind(h, m.abandon_write, "qsr_oiio_abandon_write");
        if (!abi || abi() != QSR_OIIO_ABI || !m.read || !m.free || !m.writable || !m.write ||
            !m.push_pull || !m.yee || !m.open_rows || !m.read_rows || !m.close_rows || !m.open_write ||
            !m.write_rows || !m.close_write || !m.abandon_write) {
            m = OiioModule{};
            m.error = "OpenImageIO module is of another version";
        }
    });
    return m;
}

const OiioModule& module_for(const std::string& what) {
    const OiioModule& m = loaded();
    if (!m.read) throw Error(ErrorKind::System, what + ": " + m.error);
    return m;
}

} // namespace

bool read_oiio_image(const std::string& path, OiioImage& out, std::string& why) {
    const OiioModule& m = module_for(path);
    QsrImage q{};
    char err[512] = "";
    if (m.read(path.c_str(), &q, err, sizeof err) != 0) {
        why = err;
        return false;
    }
    out.width = q.width, out.height = q.height, out.channels = q.nchannels;
    out.alpha = q.alpha, out.z = q.z, out.is_float = q.is_float != 0;
    out.data.assign(q.data, q.data + static_cast<size_t>(q.width) * q.height * q.nchannels);
    out.channel_names.assign(q.channel_names, q.channel_names + q.nchannels);
    m.free(&q);
    return true;
}

bool OiioRows::open(const std::string& path, OiioImage& out, std::string& why) {
    const OiioModule& m = module_for(path);
    QsrImage q{};
    char err[512] = "";
    if (m.open_rows(path.c_str(), &q, &band_, &rows_, err, sizeof err) != 0) {
        why = err;
        return false;
    }
    out.width = q.width, out.height = q.height, out.channels = q.nchannels;
    out.alpha = q.alpha, out.z = q.z, out.is_float = q.is_float != 0;
    out.channel_names.assign(q.channel_names, q.channel_names + q.nchannels);
    m.free(&q);
    return true;
}

OiioRows::~OiioRows() {
    if (rows_) loaded().close_rows(rows_);
}

bool OiioRows::read(int y0, int y1, float* out, std::string& why) {
    char err[512] = "";
    if (loaded().read_rows(rows_, y0, y1, out, err, sizeof err) == 0) return true;
    why = err;
    return false;
}

bool oiio_writable(const std::string& path, std::string& why) {
    char err[512] = "";
    if (module_for(path).writable(path.c_str(), err, sizeof err) == 0) return true;
    why = err;
    return false;
}

namespace {

// write_oiio_file's pixel type and meta in the module's terms (the strings stay meta's).
struct ModuleMeta {
    int type;
    std::vector<const char*> names, attrs;
    QsrImageMeta q;
    ModuleMeta(PixelType t, const ImageMeta& meta) {
        type = t == PixelType::UInt8    ? QSR_PIXEL_UINT8
               : t == PixelType::UInt16 ? QSR_PIXEL_UINT16
               : t == PixelType::Float  ? QSR_PIXEL_FLOAT
                                        : QSR_PIXEL_AUTO;
        for (const std::string& n : meta.channel_names)
            names.push_back(n.c_str());
        for (const auto& a : meta.attributes)
            attrs.insert(attrs.end(), {a.first.c_str(), a.second.c_str()});
        attrs.push_back(nullptr);
        q = QsrImageMeta{names.empty() ? nullptr : names.data(), attrs.data(), static_cast<float>(meta.pixel_aspect)};
    }
};

} // namespace

bool write_oiio_file(const std::string& path, int width, int height, int channels,
                     const float* data, PixelType type, int alpha, const ImageMeta& meta,
                     std::string& why) {
    const OiioModule& m = module_for(path);
    const ModuleMeta mm(type, meta);
    char err[512] = "";
    if (m.write(path.c_str(), width, height, channels, data, mm.type, alpha, &mm.q, err, sizeof err) == 0)
        return true;
    why = err;
    return false;
}

bool OiioWriter::open(const std::string& path, int width, int height, int channels, PixelType type, int alpha,
                      const ImageMeta& meta, std::string& why) {
    const OiioModule& m = module_for(path);
    const ModuleMeta mm(type, meta);
    char err[512] = "";
    if (m.open_write(path.c_str(), width, height, channels, mm.type, alpha, &mm.q, &out_, err, sizeof err) == 0)
        return true;
    out_ = nullptr;
    why = err;
    return false;
}

OiioWriter::~OiioWriter() {
    if (out_) loaded().abandon_write(out_);
}

bool OiioWriter::write(int y0, int y1, const float* data, std::string& why) {
    char err[512] = "";
    if (loaded().write_rows(out_, y0, y1, data, err, sizeof err) == 0) return true;
    why = err;
    return false;
}

bool OiioWriter::close(std::string& why) {
    char err[512] = "";
    ::QsrImageOut* o = out_;
    out_ = nullptr;
    if (loaded().close_write(o, err, sizeof err) == 0) return true;
    why = err;
    return false;
}

std::vector<float> fill_holes_push_pull(int width, int height, const std::vector<float>& rgba,
                                        int threads) {
    const OiioModule& m = module_for("push-pull");
    std::vector<float> rgb(3 * static_cast<size_t>(width) * height);
    char err[512] = "";
    if (m.push_pull(width, height, rgba.data(), threads, rgb.data(), err, sizeof err) != 0)
        throw Error(ErrorKind::Internal, err);
    return rgb;
}

long yee_failures(int width, int height, const float* reference, const float* test,
                  double luminance, double fov, int threads) {
    const OiioModule& m = module_for("Yee comparison");
    long failures = 0;
    char err[512] = "";
    if (m.yee(width, height, reference, test, static_cast<float>(luminance),
              static_cast<float>(fov), threads, &failures, err, sizeof err) != 0)
        throw Error(ErrorKind::Internal, std::string("compare_Yee: ") + err);
    return failures;
}

} // namespace rt
