// output.h: qsrpict's files: a new file never replaces an existing one (O_EXCL); the picture's
// stream (standard output, a new file with -o, or the file being recovered with -ro, written
// under a temporary name and put in its place only when complete); the picture being recovered;
// the plan's rays out (-Er) and their colours in (-Ec).
#pragma once
#include "qsrpict/options.h"
#include "rtrace_core/picture.h"
#include "selective/plan.h"

#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace qsrpict {

// Creates `path`, which must not exist, and opens `f` on it; a system error "tool: what" when it
// cannot be created.
void open_new_file(std::ofstream& f, const std::string& path, const std::string& what);

class PictureOutput {
  public:
    explicit PictureOutput(const Options& o);
    std::ostream& stream() { return *out_; }
    // Closes the -o file (before its header is completed in place).
    void close_file();
    // An interrupted render: the temporary file of -ro goes.
    void abandon();
    // A complete render: the temporary file of -ro replaces the recovered picture.
    void commit();

  private:
    const Options& o_;
    std::ofstream file_;
    std::string tmp_path_;
    std::ostream* out_;
};

// Reads the picture to recover (-r, -ro) into `old`, checked against this render, and returns
// the first row still to render (0 without recovery).
int read_recovered(const Options& o, int xres, int yres, rt::Picture& old);

// -Er: writes the plan's rays (to standard output for -), and the plan's pictures as a render
// would.
void write_rays(const Options& o, const qsr::Plan& plan);

// -Ec: reads one colour per plan sample (from standard input for -), all checked before any
// output is made.
std::vector<float> read_colours(const Options& o, const qsr::Plan& plan);

} // namespace qsrpict
