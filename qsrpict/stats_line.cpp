// stats_line.cpp: the RENDER_STATS= line reserved and filled in place (see stats_line.h).
#include "qsrpict/stats_line.h"

#include "rtrace_core/error.h"

#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

namespace qsrpict {
namespace {

// The header line that carries a selective render's rays and time, reserved blank and filled in.
const char* const kStatsKey = "RENDER_STATS= ";
constexpr size_t kStatsWidth = 100;

// Fills the reserved RENDER_STATS= line of the picture written at offset `base` of fd. The line's
// place follows from the header as PictureWriter writes it; the reserved blanks are checked first,
// so a file that is not what we wrote is left alone.
void patch_stats_line(int fd, off_t base, const rt::PictureHeader& h, const std::string& text) {
    off_t off = base + static_cast<off_t>(std::strlen("#?RADIANCE\n"));
    const std::string blank = kStatsKey + std::string(kStatsWidth, ' ');
    for (const std::string& line : h.lines) {
        if (line.rfind("FORMAT=", 0) == 0) continue;
        if (line == blank) break;
        off += static_cast<off_t>(line.size() + 1);
    }
    std::string seen(blank.size(), '\0');
    if (::pread(fd, &seen[0], seen.size(), off) != static_cast<ssize_t>(seen.size()) || seen != blank) return;
    std::string filled = text.substr(0, kStatsWidth);
    filled.resize(kStatsWidth, ' ');
    const size_t key = std::strlen(kStatsKey);
    if (::pwrite(fd, filled.data(), filled.size(), off + static_cast<off_t>(key)) != static_cast<ssize_t>(filled.size()))
        throw rt::system_error(std::string(kTool) + ": cannot complete the header");
}

} // namespace

void StatsLine::reserve(const Options& o, rt::PictureHeader& header) {
    struct stat st;
    if (!o.output.empty()) {
        fd_ = -2; // opened by fill(), once the file is complete
    } else if (::fstat(1, &st) == 0 && S_ISREG(st.st_mode) && !(::fcntl(1, F_GETFL) & O_APPEND)) {
        fd_ = 1;
        base_ = ::lseek(1, 0, SEEK_CUR);
        if (base_ < 0) fd_ = -1;
    }
    if (fd_ != -1) header.lines.push_back(kStatsKey + std::string(kStatsWidth, ' '));
}

void StatsLine::fill(const Options& o, const rt::PictureHeader& header, const std::string& text) const {
    if (fd_ == -1) return;
    // Standard output redirected to a file is usually write-only: reopen it to read the
    // placeholder back before writing over it (left blank where that is not possible).
    std::cout.flush();
    int fd = ::open(fd_ == 1 ? "/proc/self/fd/1" : o.output.c_str(), O_RDWR);
    if (fd < 0 && fd_ != 1) throw rt::system_error(std::string(kTool) + ": cannot reopen \"" + o.output + "\"");
    if (fd >= 0) {
        patch_stats_line(fd, base_, header, text);
        ::close(fd);
    }
}

std::string render_stats(const Options& o, const rt::Renderer& ren, const qsr::Plan& plan, double wall,
                         uint64_t guide_primary) {
    char stats[256] = "";
    if (!o.colours_in.empty())
        std::snprintf(stats, sizeof stats, "%llu samples (%.2f%% of pixels) traced by another renderer (-Ec), %.3f s",
                      static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), wall);
    else if (o.sel.trace_step > 0)
        std::snprintf(stats, sizeof stats, "%llu rays, %llu samples (%.2f%% of pixels), %.3f s, guide %llu primary rays",
                      static_cast<unsigned long long>(ren.stats().rays.load()),
                      static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), wall,
                      static_cast<unsigned long long>(guide_primary));
    else
        std::snprintf(stats, sizeof stats, "%llu rays, %llu samples (%.2f%% of pixels), %.3f s",
                      static_cast<unsigned long long>(ren.stats().rays.load()),
                      static_cast<unsigned long long>(plan.samples), 100.0 * plan.fraction(), wall);
    return stats;
}

} // namespace qsrpict
