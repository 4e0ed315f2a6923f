// ambient_file.h: the -af ambient file, shared by every process that renders with it: a Radiance
// header that records the ambient options, then fixed-size records appended under fcntl locks.
#pragma once
#include "rtrace_core/ambient_cache.h"

#include <string>
#include <vector>

namespace rt {

// File layout (docs/ambient.md): "#?RADIANCE", the command line, SOFTWARE=, CAPDATE=, GMT=,
// QSR_AMBIENT= (the options that change ambient values), QSR_SCENE_CUBE=, FORMAT=Radiance_ambval,
// a blank line, the 4-byte magic "QSA" 85, then 85-byte records: level (1 byte) and 21 big-endian
// IEEE floats (weight, position, normal, radius, second radius, its axis, position gradient,
// direction gradient, value). Files of the earlier 69-byte layout (no second radius) are refused.
// Stock Radiance's own records (magic 561, 67 bytes) are a different layout: each program refuses
// the other's file with a message instead of misreading it.
class AmbientFile {
  public:
    static constexpr size_t kRecordSize = 85;

    // Opens path, creating it with this header when it does not exist or is empty. An existing
    // file must carry the same `options` and `cube` strings, else rt::Error (user) says which
    // differ. The records already in it are read (take them with take_loaded()). A file that can
    // only be read is used read-only.
    AmbientFile(const std::string& path, const std::string& command, const std::string& options,
                const std::string& cube);
    ~AmbientFile();
    AmbientFile(const AmbientFile&) = delete;
    AmbientFile& operator=(const AmbientFile&) = delete;

    std::vector<AmbientRecord> take_loaded() { return std::move(loaded_); }
    // Under an exclusive lock: reads what other processes appended since the last sync, appends
    // `mine`, and returns the others' records. Not thread-safe: callers serialise.
    std::vector<AmbientRecord> sync(const std::vector<AmbientRecord>& mine);

    bool read_only() const { return read_only_; }
    size_t bad_records() const { return bad_; } // unreadable records skipped (and a cut-off tail)
    const std::string& path() const { return path_; }

    static void encode(const AmbientRecord& r, unsigned char* out);
    static bool decode(const unsigned char* in, AmbientRecord& r); // false: not a valid record

  private:
    std::string path_;
    int fd_ = -1;
    bool read_only_ = false;
    long long pos_ = 0; // end of the records this process has seen
    size_t bad_ = 0;
    std::vector<AmbientRecord> loaded_;

    void lock(bool exclusive);
    void unlock();
    std::vector<AmbientRecord> read_new(bool may_truncate);
};

} // namespace rt
