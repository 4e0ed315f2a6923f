// plugin.cpp: loading modules with dlopen (plugin.h).
#include "rtrace_core/plugin.h"

#include <dlfcn.h>

namespace rt {

void* open_plugin(const std::vector<std::string>& paths, std::string& error) {
    error.clear();
    for (const std::string& p : paths) {
        if (void* h = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL)) return h;
        const char* e = ::dlerror();
        error += (error.empty() ? "" : "; ") + std::string(e ? e : p);
    }
    return nullptr;
}

void* plugin_symbol(void* module, const char* name) {
    return module ? ::dlsym(module, name) : nullptr;
}

} // namespace rt
