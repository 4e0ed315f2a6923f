// xform.cpp: the xform tool, as stock xform(1) (rtrace_core/xform.cpp does the work).
#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/scene_tools.h"
#include "rtrace_core/tool_main.h"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

int run(int argc, char** argv) {
    try {
        // Written as it goes: an endless array into head ends when head does.
        rt::xform(std::vector<std::string>(argv, argv + argc), nullptr, std::cout, rt::executable_dir());
    } catch (const rt::Error&) {
        std::cout.flush(); // what it wrote before failing, as stock
        throw;
    }
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout))
        throw rt::system_error("error writing standard output");
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("xform", run, argc, argv); }
