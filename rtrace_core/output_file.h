// output_file.h: the one way qsr writes a file: under a temporary name beside it, renamed into
// place only when complete (Ninja's habit), so that a failed or interrupted write leaves nothing
// half-written. Header-only, so that the OpenImageIO modules use it without linking the core.
#pragma once
#include "rtrace_core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace rt {

// True if something (a file of any kind) is at path.
inline bool file_exists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

// rt::system_error without the core's library (the modules do not link it).
inline Error output_system_error(const std::string& what) {
    return Error(ErrorKind::System, what + ": " + std::strerror(errno));
}

// A new temporary file beside `path` (".tmp-PID-N-name", made with O_EXCL: it keeps the name's
// extension, which OpenImageIO goes by); the writer fills temp_path() by any means, then commit()
// puts it at path. A file not committed is removed.
class OutputFile {
  public:
    explicit OutputFile(const std::string& path) : path_(path) {
        const size_t slash = path.find_last_of('/');
        const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
        const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
        int fd = -1;
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
            tmp_ = dir + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(attempt) +
                   "-" + base;
            fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
            if (fd < 0 && errno != EEXIST) throw output_system_error(path + ": cannot create");
        }
        if (fd < 0) throw output_system_error(path + ": cannot create a temporary file");
        ::close(fd);
    }
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile() {
        if (!committed_) ::unlink(tmp_.c_str());
    }
    const std::string& path() const { return path_; }
    const std::string& temp_path() const { return tmp_; }
    // Renames the finished file onto path; with replace false it is linked instead, which fails
    // where a file appeared at path meanwhile: never a clobber.
    void commit(bool replace = true) {
        if (replace ? std::rename(tmp_.c_str(), path_.c_str()) != 0
                    : ::link(tmp_.c_str(), path_.c_str()) != 0)
            throw output_system_error(path_ + ": cannot " + (replace ? "rename " : "link ") + tmp_ +
                               " into place");
        if (!replace) ::unlink(tmp_.c_str());
        committed_ = true;
    }

  private:
    std::string path_, tmp_;
    bool committed_ = false;
};

} // namespace rt
