// xform.cpp: the xform tool, as stock xform(1) (rtrace_core/xform.cpp does the work).
#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/scene_tools.h"
#include "rtrace_core/tool_main.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

int run(int argc, char** argv) {
    std::string out;
    try {
        rt::xform(std::vector<std::string>(argv, argv + argc), nullptr, out, rt::executable_dir());
    } catch (const rt::Error&) {
        std::fwrite(out.data(), 1, out.size(), stdout); // what it wrote before failing, as stock
        std::fflush(stdout);
        throw;
    }
    rt::write_stdout(out);
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("xform", run, argc, argv); }
