// xform.cpp: the xform tool, as stock xform(1) (rtrace_core/xform.cpp does the work).
#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/scene_tools.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::vector<std::string> av(argv, argv + argc);
    try {
        rt::xform(av, nullptr, std::cout, rt::executable_dir()); // written as it goes
    } catch (const rt::Error& e) {
        std::cout.flush(); // what it wrote before failing, as stock
        std::fprintf(stderr, "xform: fatal - %s\n", rt::printable(e.what()).c_str());
        return e.exit_code();
    }
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "xform: fatal - error writing standard output: %s\n", std::strerror(errno));
        return 2;
    }
    return 0;
}
