// oiio_lazy.cpp: nconv's binding of the OpenImageIO table: librecon_oiio.so, next to the tools in
// ../lib, is loaded the first time a run needs it (push-pull, a G-buffer, an -o other than RGBE).
#include "recon/oiio_api.h"

#include "rtrace_core/error.h"
#include "rtrace_core/plugin.h"
#include "rtrace_core/scene_lexer.h"

#include <string>

namespace rt::recon {

namespace {

const OiioApi* load() {
    const std::string path = executable_dir() + "/../lib/librecon_oiio.so";
    std::string why;
    void* h = open_plugin({path}, why);
    if (!h) throw Error(ErrorKind::System, "cannot load OpenImageIO support: " + why);
    using Entry = const OiioApi* (*)();
    auto entry = reinterpret_cast<Entry>(plugin_symbol(h, "recon_oiio_api_v1"));
    if (!entry) throw Error(ErrorKind::System, path + ": no entry point recon_oiio_api_v1");
    return entry();
}

} // namespace

const OiioApi& oiio_api() {
    static const OiioApi* api = load(); // once per process, on first use
    return *api;
}

} // namespace rt::recon
