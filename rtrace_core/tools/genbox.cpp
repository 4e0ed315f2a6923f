// genbox.cpp: the genbox tool, as stock genbox(1) (rtrace_core/genbox.cpp does the work).
#include "rtrace_core/scene_tools.h"
#include "rtrace_core/tool_main.h"

#include <string>
#include <vector>

namespace {

int run(int argc, char** argv) {
    std::string out;
    rt::genbox(std::vector<std::string>(argv, argv + argc), out);
    rt::write_stdout(out);
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("genbox", run, argc, argv); }
