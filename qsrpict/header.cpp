// header.cpp: the picture header qsrpict writes (see header.h).
#include "qsrpict/header.h"

#include "selective/plan_header.h"

#include <cstdio>
#include <ctime>

namespace qsrpict {
namespace {

std::string now_header(const char* var, bool gmt) {
    std::time_t t = std::time(nullptr);
    std::tm tmv;
    if (gmt) gmtime_r(&t, &tmv);
    else localtime_r(&t, &tmv);
    char buf[64];
    std::strftime(buf, sizeof(buf), "%Y:%m:%d %H:%M:%S", &tmv);
    return std::string(var) + " " + buf;
}

} // namespace

rt::PictureHeader picture_header(const Options& o, const rt::Picture& old, double pa, const qsr::Plan* plan,
                                 bool anchored) {
    rt::PictureHeader header;
    if (!o.recover.empty()) {
        header = old.header;
        header.lines.push_back(o.command_line);
        return header;
    }
    header.lines.push_back(o.command_line);
    header.lines.push_back(std::string("SOFTWARE= qsr ") + QSR_VERSION + " qsrpict (RADIANCE 6.1 compatible)");
    header.lines.push_back("VIEW=" + o.pic.view.str());
    if (pa < 0.995 || pa > 1.005) {
        char b[64];
        std::snprintf(b, sizeof(b), "PIXASPECT=%f", pa);
        header.lines.push_back(b);
    }
    header.lines.push_back(now_header("CAPDATE=", false));
    header.lines.push_back(now_header("GMT=", true));
    header.lines.push_back("PRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333");
    if (plan)
        for (const std::string& line : qsr::plan_header_lines(o.sel, *plan, anchored)) header.lines.push_back(line);
    return header;
}

} // namespace qsrpict
