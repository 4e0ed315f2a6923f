// output.cpp: new files made with O_EXCL, and the picture's output stream (see output.h).
#include "qsrpict/output.h"

#include "rtrace_core/error.h"
#include "selective/external.h"
#include "selective/plan_pictures.h"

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

void PictureOutput::close_file() {
    if (!o_.output.empty()) file_.close();
}

void PictureOutput::abandon() {
    if (o_.recover_in_place) {
        file_.close();
        std::remove(tmp_path_.c_str());
    }
}

void PictureOutput::commit() {
    if (o_.recover_in_place) {
        file_.close();
        if (std::rename(tmp_path_.c_str(), o_.recover.c_str()) != 0)
            throw rt::system_error(std::string(kTool) + ": cannot replace \"" + o_.recover + "\"");
    }
}

int read_recovered(const Options& o, int xres, int yres, rt::Picture& old) {
    if (o.recover.empty()) return 0;
    old = rt::read_picture_file(o.recover, true);
    if (old.width != xres || old.height != yres)
        usage_error(std::string(kTool) + ": " + o.recover + ": picture is " + std::to_string(old.width) + "x" +
                    std::to_string(old.height) + ", this render is " + std::to_string(xres) + "x" +
                    std::to_string(yres));
    if (o.selective() && old.header.is_sparse() != (o.sel.mode == qsr::Mode::Quadtree))
        usage_error(std::string(kTool) + ": " + o.recover + ": not a picture of the " +
                    qsr::mode_name(o.sel.mode) + " mode");
    return old.rows_read;
}

void write_rays(const Options& o, const qsr::Plan& plan) {
    std::ofstream rf;
    if (o.rays_out != "-") open_new_file(rf, o.rays_out, "cannot create \"" + o.rays_out + "\"");
    std::ostream& ro = o.rays_out == "-" ? std::cout : rf;
    qsr::write_plan_rays(ro, plan, o.pic.view);
    ro.flush();
    if (!ro) throw rt::system_error(std::string(kTool) + ": cannot write rays to \"" + o.rays_out + "\"");
    qsr::write_plan_pictures(o.sel, plan, o.command_line);
    if (o.report_interval > 0)
        std::fprintf(stderr, "%s: %s plan from %s: %llu rays written%s\n", kTool, qsr::mode_name(plan.mode),
                     o.sel.guide.c_str(), static_cast<unsigned long long>(plan.samples),
                     qsr::rays_need_limit(o.pic.view) ? " (aft clipping: trace them with rtrace -ld)" : "");
}

std::vector<float> read_colours(const Options& o, const qsr::Plan& plan) {
    std::ifstream cf;
    if (o.colours_in != "-") {
        cf.open(o.colours_in);
        if (!cf) throw rt::system_error(std::string(kTool) + ": cannot open colours \"" + o.colours_in + "\"");
    }
    return qsr::read_plan_colours(o.colours_in == "-" ? std::cin : cf, o.colours_in == "-" ? "<stdin>" : o.colours_in,
                                  plan.samples);
}

} // namespace qsrpict
