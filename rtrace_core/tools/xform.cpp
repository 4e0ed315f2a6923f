// xform.cpp: the xform tool, as stock xform(1) (rtrace_core/xform.cpp does the work).
#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/scene_tools.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::vector<std::string> av(argv, argv + argc);
    std::string out;
    try {
        rt::xform(av, nullptr, out, rt::executable_dir());
    } catch (const rt::Error& e) {
        std::fwrite(out.data(), 1, out.size(), stdout); // what it wrote before failing, as stock
        std::fflush(stdout);
        std::fprintf(stderr, "xform: fatal - %s\n", e.what());
        return e.exit_code();
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "xform: fatal - error writing standard output: %s\n", std::strerror(errno));
        return 2;
    }
    return 0;
}
