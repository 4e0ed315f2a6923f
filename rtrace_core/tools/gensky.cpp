// gensky.cpp: the gensky tool, as stock gensky(1) (rtrace_core/gensky.cpp does the work).
#include "rtrace_core/scene_tools.h"
#include "rtrace_core/tool_main.h"

#include <string>
#include <vector>

namespace {

int run(const std::vector<std::string>& argv) {
    std::string out;
    rt::gensky(argv, out);
    rt::write_stdout(out);
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main("gensky", run, argc, argv); }
