// cal_files.cpp: the search path for function and data files, and the cache of parsed files.
#include "rtrace_core/cal/cal_files.h"

#include "rtrace_core/error.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace rt::cal {

namespace {
bool readable(const std::string& p) {
    return ::access(p.c_str(), R_OK) == 0;
}

std::string program_dir() {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
    if (n <= 0) return "";
    std::string exe(buf, static_cast<std::size_t>(n));
    std::size_t slash = exe.rfind('/');
    return slash == std::string::npos ? "" : exe.substr(0, slash);
}
} // namespace

SearchPath SearchPath::standard() {
    SearchPath sp;
    const char* rp = std::getenv("RAYPATH");
    if (rp && *rp) {
        std::string s(rp);
        std::size_t start = 0;
        for (;;) {
            std::size_t colon = s.find(':', start);
            std::string d =
                s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
            if (!d.empty()) sp.dirs.push_back(d);
            if (colon == std::string::npos) break;
            start = colon + 1;
        }
    } else {
        sp.dirs.push_back(".");
    }
    if (const char* lib = std::getenv("QSR_LIB"); lib && *lib) {
        sp.dirs.push_back(lib);
    } else {
        std::string dir = program_dir();
        if (!dir.empty() && readable(dir + "/../lib/rayinit.cal"))
            sp.dirs.push_back(dir + "/../lib");
#ifdef QSR_LIB_DIR
        sp.dirs.push_back(QSR_LIB_DIR);
#endif
    }
    return sp;
}

std::string SearchPath::find(const std::string& name) const {
    if (name.empty()) return "";
    if (name.find('/') != std::string::npos) return readable(name) ? name : "";
    for (const std::string& d : dirs) {
        std::string p = d == "." ? name : d + "/" + name;
        if (readable(p)) return p;
    }
    return "";
}

std::string read_text_file(const std::string& path) {
    // Only regular files: a device or a pipe named by a scene (/dev/zero) would never end.
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) throw system_error("cannot open \"" + path + "\"");
    if (!S_ISREG(st.st_mode))
        throw Error(ErrorKind::User, "\"" + path + "\" is not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw system_error("cannot open \"" + path + "\"");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw system_error("cannot read \"" + path + "\"");
    return ss.str();
}

std::shared_ptr<const Unit> CalFiles::unit(const std::string& name) {
    if (name == ".") return nullptr;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = units_.find(name);
        if (it != units_.end()) return it->second;
    }
    std::string p = path_.find(name);
    if (p.empty()) throw Error(ErrorKind::System, "cannot find function file \"" + name + "\"");
    auto u = std::make_shared<const Unit>(parse_unit(read_text_file(p), p));
    std::lock_guard<std::mutex> lock(mutex_);
    return units_.emplace(name, u).first->second;
}

void CalFiles::add_text(const std::string& name, const std::string& text) {
    auto u = std::make_shared<const Unit>(parse_unit(text, name));
    std::lock_guard<std::mutex> lock(mutex_);
    units_[name] = u;
}

} // namespace rt::cal
