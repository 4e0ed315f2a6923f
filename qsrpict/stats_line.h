// stats_line.h: the RENDER_STATS= header line of a selective picture written to a file: reserved
// blank in the header before the render, and filled in place with its rays and time once they
// are known. A pipe cannot be rewritten, so a streamed picture carries the plan's lines only.
#pragma once
#include "qsrpict/options.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/render.h"
#include "selective/plan.h"

#include <string>
#include <sys/types.h>

namespace qsrpict {

class StatsLine {
  public:
    // Reserves the line in `header` where the picture goes to a file qsrpict can write again: a
    // fresh picture to -o, or standard output redirected to a regular file (not appended to).
    void reserve(const Options& o, rt::PictureHeader& header);
    bool reserved() const { return fd_ != -1; }
    // Fills the reserved line with `text` (the -o file closed already). Standard output is
    // reopened to read the blank line back; where that is not possible it stays blank.
    void fill(const Options& o, const rt::PictureHeader& header, const std::string& text) const;

  private:
    int fd_ = -1; // -1: none, 1: standard output, -2: the -o file
    off_t base_ = 0; // where the picture starts in standard output's file
};

// The line's text: the rays (the traced guide's included, its primary rays named apart), the
// samples (traced by another renderer with -Ec) and the time.
std::string render_stats(const Options& o, const rt::Renderer& ren, const qsr::Plan& plan, double wall,
                         uint64_t guide_primary = 0);

} // namespace qsrpict
