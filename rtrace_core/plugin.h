// plugin.h: the one loader of qsr's modules (the OpenImageIO bindings, loaded only when a run
// needs them), as OIIO's Plugin::open/getsym: dlopen with RTLD_NOW | RTLD_LOCAL, then dlsym.
#pragma once
#include <string>
#include <vector>

namespace rt {

// Opens the first of `paths` that loads, or returns nullptr with `error` holding each failure's
// reason ("; " between them). A module stays loaded for the rest of the process.
void* open_plugin(const std::vector<std::string>& paths, std::string& error);
// The address of `name` in an open module, or nullptr.
void* plugin_symbol(void* module, const char* name);

} // namespace rt
