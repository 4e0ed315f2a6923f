// output.cpp: new files made with O_EXCL, and the picture's output stream (see output.h).
#include "qsrpict/output.h"

#include "rtrace_core/error.h"
#include "rtrace_core/view.h"
#include "selective/external.h"

#include <cstdio>
#include <fcntl.h>
#include <iostream>
#include <unistd.h>

namespace qsrpict {

void open_new_file(std::ofstream& f, const std::string& path, const std::string& what) {
    int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) throw rt::system_error(std::string(kTool) + ": " + what);
    ::close(fd);
    f.open(path, std::ios::binary | std::ios::trunc);
}

PictureOutput::PictureOutput(const Options& o) : o_(o), out_(&std::cout) {
    if (o.recover_in_place) {
        tmp_path_ = o.recover + ".qsrpict-" + std::to_string(getpid());
        file_.open(tmp_path_, std::ios::binary | std::ios::trunc);
        if (!file_) throw rt::system_error(std::string(kTool) + ": cannot write \"" + tmp_path_ + "\"");
        out_ = &file_;
    } else if (!o.output.empty()) {
        open_new_file(file_, o.output, "cannot create output \"" + o.output + "\"");
        out_ = &file_;
    }
}

PictureOutput::~PictureOutput() {
    if (ended_) return;
    // A render that failed (an error, out of memory): no half picture is left behind; the -o
    // file was made by this run (O_EXCL), so it is this run's to remove.
    file_.close();
    if (o_.recover_in_place)
        std::remove(tmp_path_.c_str());
    else if (!o_.output.empty())
        std::remove(o_.output.c_str());
}

void PictureOutput::close_file() {
    if (!o_.output.empty()) file_.close();
}

void PictureOutput::abandon() {
    ended_ = true; // an interrupted -o picture stays, to be recovered
    if (o_.recover_in_place) {
        file_.close();
        std::remove(tmp_path_.c_str());
    }
}

void PictureOutput::commit() {
    ended_ = true;
    if (o_.recover_in_place) {
        file_.close();
        if (std::rename(tmp_path_.c_str(), o_.recover.c_str()) != 0)
            throw rt::system_error(std::string(kTool) + ": cannot replace \"" + o_.recover + "\"");
    }
}

void Recovery::open(Options& o) {
    if (o.recover.empty()) return;
    const std::string flag = o.recover_in_place ? "-ro " : "-r ";
    rt::open_picture_file(in_, o.recover);
    reader_ = std::make_unique<rt::PictureReader>(in_, o.recover);
    head_.header = reader_->header();
    head_.width = reader_->width();
    head_.height = reader_->height();
    if (!o.selective() && head_.header.is_sparse())
        usage_error(std::string(kTool) + ": " + flag + o.recover +
                    ": a sparse sample picture (SAMPLED_PIXELS=): recover it with the -E options that made it");
    if (o.selective() && head_.header.is_sparse() != (o.sel.mode == qsr::Mode::Quadtree))
        usage_error(std::string(kTool) + ": " + o.recover + ": not a picture of the " +
                    qsr::mode_name(o.sel.mode) + " mode");
    const std::string pv_text = head_.header.view();
    if (!pv_text.empty()) {
        rt::View pv;
        rt::parse_view_string(pv, pv_text, o.recover);
        // The command line's own view where it is the picture's (its numbers in full).
        if (o.pic.view.str() != pv.str()) {
            if (o.pic.view.str() != rt::View().str())
                usage_error(std::string(kTool) + ": " + flag + o.recover +
                            ": the picture was rendered with another view (VIEW=" + pv.str() +
                            "); give no view options to recover it, or that view");
            o.pic.view = pv;
        }
    }
    o.pic.xres = head_.width;
    o.pic.yres = head_.height;
    o.pic.pa = 0; // the resolution as it is
}

int Recovery::copy_rows(rt::PictureWriter& writer) {
    if (!reader_) return 0;
    const int w = head_.width;
    std::vector<float> rgb(3 * static_cast<size_t>(w));
    std::vector<uint8_t> sampled(static_cast<size_t>(w));
    const bool sparse = head_.header.is_sparse();
    while (reader_->read_row(rgb.data(), sampled.data()))
        writer.write_row(rgb.data(), sparse ? sampled.data() : nullptr);
    return reader_->rows_read();
}

void write_rays(const Options& o, qsr::UnitSource& units) {
    std::ofstream rf;
    if (o.rays_out != "-") open_new_file(rf, o.rays_out, "cannot create \"" + o.rays_out + "\"");
    std::ostream& ro = o.rays_out == "-" ? std::cout : rf;
    qsr::write_plan_rays(ro, units, o.pic.view);
    ro.flush();
    if (!ro) throw rt::system_error(std::string(kTool) + ": cannot write rays to \"" + o.rays_out + "\"");
    if (o.report_interval > 0)
        std::fprintf(stderr, "%s: %s plan from %s: %llu rays written%s\n", kTool, qsr::mode_name(units.plan().mode),
                     o.sel.guide_name().c_str(), static_cast<unsigned long long>(units.plan().samples),
                     qsr::rays_need_limit(o.pic.view) ? " (aft clipping: trace them with rtrace -ld)" : "");
}

ColoursIn::ColoursIn(const Options& o, uint64_t samples)
    : name_(o.colours_in == "-" ? "<stdin>" : o.colours_in) {
    if (o.colours_in == "-") {
        reader_ = std::make_unique<qsr::ColourReader>(std::cin, name_, samples);
        return;
    }
    auto open = [&] {
        file_.close();
        file_.clear();
        file_.open(o.colours_in);
        if (!file_) throw rt::system_error(std::string(kTool) + ": cannot open colours \"" + o.colours_in + "\"");
    };
    open();
    { // every line checked, none kept
        qsr::ColourReader check(file_, name_, samples);
        float rgb[3];
        for (uint64_t k = 0; k < samples; ++k) check.next(rgb);
        check.finish();
    }
    open();
    reader_ = std::make_unique<qsr::ColourReader>(file_, name_, samples);
}

void ColoursIn::emit(qsr::UnitSource& units, int first_row,
                     const std::function<void(int, const float*, const uint8_t*)>& emit) {
    qsr::emit_unit_colours(units, [&](float* rgb) { reader_->next(rgb); }, first_row, emit);
    reader_->finish();
}

} // namespace qsrpict
