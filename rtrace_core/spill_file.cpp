// spill_file.cpp: the unlinked temporary file of a streamed render (see spill_file.h).
#include "rtrace_core/spill_file.h"

#include "rtrace_core/error.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fcntl.h>
#include <unistd.h>
#include <vector>

namespace rt {

SpillFile::SpillFile(const std::string& what) : what_(what) {
    const char* dir = std::getenv("TMPDIR");
    const std::string folder = dir && *dir ? dir : "/tmp", path = folder + "/qsr-spill-XXXXXX";
    std::vector<char> name(path.begin(), path.end());
    name.push_back('\0');
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0)
        throw system_error("cannot make a temporary file for the " + what_ + " in " + folder);
    ::unlink(name.data()); // gone from the folder at once: freed when closed, however we end
}

SpillFile::~SpillFile() {
    if (fd_ >= 0) ::close(fd_);
}

uint64_t SpillFile::append(const void* data, size_t n) {
    const uint64_t at = size_;
    write(at, data, n);
    return at;
}

void SpillFile::write(uint64_t at, const void* data, size_t n) {
    const char* p = static_cast<const char*>(data);
    for (size_t done = 0; done < n;) {
        const ssize_t k = ::pwrite(fd_, p + done, n - done, static_cast<off_t>(at + done));
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) throw system_error("cannot write the " + what_ + " to a temporary file");
        done += static_cast<size_t>(k);
    }
    size_ = std::max(size_, at + n);
}

void SpillFile::read(uint64_t at, void* data, size_t n) const {
    if (at + n > size_)
        throw Error(ErrorKind::Internal, "the " + what_ + ": read past the temporary file's end");
    char* p = static_cast<char*>(data);
    for (size_t done = 0; done < n;) {
        const ssize_t k = ::pread(fd_, p + done, n - done, static_cast<off_t>(at + done));
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) throw system_error("cannot read the " + what_ + " from a temporary file");
        done += static_cast<size_t>(k);
    }
}

} // namespace rt
