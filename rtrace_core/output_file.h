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

// A new temporary file beside `path` ("path.tmpPID_N", made with O_EXCL); the writer fills
// temp_path() by any means, then commit() renames it onto path. A file not committed is removed.
class OutputFile {
  public:
    explicit OutputFile(const std::string& path) : path_(path) {
        int fd = -1;
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
            tmp_ = path + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(attempt);
            fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
            if (fd < 0 && errno != EEXIST) throw system_error(path + ": cannot create");
        }
        if (fd < 0) throw system_error(path + ": cannot create a temporary file");
        ::close(fd);
    }
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile() {
        if (!committed_) ::unlink(tmp_.c_str());
    }
    const std::string& path() const { return path_; }
    const std::string& temp_path() const { return tmp_; }
    void commit() {
        if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
            throw system_error(path_ + ": cannot rename " + tmp_ + " into place");
        committed_ = true;
    }

  private:
    std::string path_, tmp_;
    bool committed_ = false;
};

} // namespace rt
