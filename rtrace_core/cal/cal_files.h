// cal_files.h: finding function and data files as stock does (current folder, RAYPATH, then
// qsr's own library folder) and the set of parsed .cal files, each parsed once.
#pragma once
#include "rtrace_core/cal/cal_parse.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rt::cal {

struct SearchPath {
    std::vector<std::string> dirs;
    // ".", the RAYPATH folders (colon-separated; the variable, when set, replaces "."), then
    // qsr's library folder: $QSR_LIB if set, else ../lib beside the running program, else the
    // source tree's lib/ (for runs from a build folder).
    static SearchPath standard();
    // The file's path: as given when it holds a '/', else the first folder that has it; ""
    // when none does.
    std::string find(const std::string& name) const;
};

// Parsed .cal files by name, and rayinit.cal (the global definitions). Thread-safe.
class CalFiles {
  public:
    explicit CalFiles(SearchPath path = SearchPath::standard()) : path_(std::move(path)) {}
    // The parsed file; null for "." (stock's "no file"). Throws rt::Error: system when the
    // file cannot be found or read, user for a syntax error.
    std::shared_ptr<const Unit> unit(const std::string& name);
    // rayinit.cal, found on the path like any file.
    std::shared_ptr<const Unit> global() { return unit("rayinit.cal"); }
    // Registers text under a name, as if a file of that name had been read (tests, tools).
    void add_text(const std::string& name, const std::string& text);
    const SearchPath& path() const { return path_; }

  private:
    SearchPath path_;
    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const Unit>> units_;
};

// Reads a whole file; throws rt::Error (system) naming it.
std::string read_text_file(const std::string& path);

} // namespace rt::cal
