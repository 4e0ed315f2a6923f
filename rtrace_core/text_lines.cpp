// text_lines.cpp: text files with an optional Radiance header, line by line (see text_lines.h).
#include "rtrace_core/text_lines.h"

namespace rt {

bool TextLines::next(std::string& line) {
    while (std::getline(in_, line)) {
        ++n_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (n_ == 1 && line.rfind(magic_, 0) == 0) {
            open_ = true;
            continue;
        }
        header_ = open_;
        if (open_ && line.empty()) open_ = false;
        return true;
    }
    header_ = false;
    return false;
}

} // namespace rt
