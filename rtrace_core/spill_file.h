// spill_file.h: an unlinked temporary file that holds what a streamed render has done with but
// must read again later (a band at a time), so that memory holds the bands in use and the disk
// the rest, whatever the picture's height.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace rt {

// A file in $TMPDIR (else /tmp), unlinked as soon as it is made: nothing is left behind, however
// the process ends. Blocks are appended and read back by their offset, from any thread.
class SpillFile {
  public:
    // `what` names the contents in errors ("anchor values").
    explicit SpillFile(const std::string& what);
    ~SpillFile();
    SpillFile(const SpillFile&) = delete;
    SpillFile& operator=(const SpillFile&) = delete;
    // Appends n bytes; returns where they start. Not to be called from two threads at once.
    uint64_t append(const void* data, size_t n);
    // Writes n bytes at offset `at` (a plane filled out of order), the file growing as needed.
    // Not to be called from two threads at once, nor with append.
    void write(uint64_t at, const void* data, size_t n);
    // Reads n bytes from offset `at` (all of them written before). Thread safe.
    void read(uint64_t at, void* data, size_t n) const;
    // Bytes appended so far.
    uint64_t size() const { return size_; }

  private:
    int fd_ = -1;
    uint64_t size_ = 0;
    std::string what_;
};

} // namespace rt
