// output.h: qsrpict's files: a new file never replaces an existing one (O_EXCL); the picture's
// stream (standard output, a new file with -o, or the file being recovered with -ro, written
// under a temporary name and put in its place only when complete); the picture being recovered;
// the plan's rays out (-Er) and their colours in (-Ec).
#pragma once
#include "qsrpict/options.h"
#include "rtrace_core/picture.h"
#include "selective/external.h"
#include "selective/plan.h"

#include <fstream>
#include <functional>
#include <memory>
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
    // Neither committed nor abandoned (the render failed): the -o file, or -ro's temporary one,
    // is removed.
    ~PictureOutput();
    PictureOutput(const PictureOutput&) = delete;
    PictureOutput& operator=(const PictureOutput&) = delete;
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
    bool ended_ = false;
};

// The picture being recovered (-r, -ro), read a scanline at a time: its header first, its rows
// as they are copied into the new picture, so that memory does not grow with its size.
class Recovery {
  public:
    // Opens o.recover (nothing to do without -r or -ro). As rpict, the render takes its view and
    // resolution from the picture: o.pic's view, size and pixel aspect are set from it; a view
    // on the command line other than the picture's is a user error, and so is a sparse sample
    // picture without -E, or one of another selective mode. Call before check_options().
    void open(Options& o);
    // The picture's header and size (no pixels); empty without recovery.
    const rt::Picture& head() const { return head_; }
    // Copies the rows the picture holds to the writer and returns how many (the first row still
    // to render; 0 without recovery).
    int copy_rows(rt::PictureWriter& writer);

  private:
    std::ifstream in_;
    std::unique_ptr<rt::PictureReader> reader_;
    rt::Picture head_;
};

// -Er: writes the plan's rays (to standard output for -) unit by unit as the plan is made.
void write_rays(const Options& o, qsr::UnitSource& units);

// -Ec: one colour per plan sample (from standard input for -), read as the picture is written. A
// file is read through once first, so that its errors stop the render before any output is
// made; standard input is read once, and an error there ends the render where it is met (an -o
// picture is then removed).
class ColoursIn {
  public:
    ColoursIn(const Options& o, uint64_t samples);
    // Emits the picture's rows from first_row, as Stage::render would (external.h).
    void emit(qsr::UnitSource& units, int first_row,
              const std::function<void(int row, const float* rgb, const uint8_t* sampled)>& emit);

  private:
    std::string name_;
    std::ifstream file_;
    std::unique_ptr<qsr::ColourReader> reader_;
};

} // namespace qsrpict
