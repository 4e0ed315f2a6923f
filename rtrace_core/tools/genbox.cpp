// genbox.cpp: the genbox tool, as stock genbox(1) (rtrace_core/genbox.cpp does the work).
#include "rtrace_core/error.h"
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
        rt::genbox(av, out);
    } catch (const rt::Error& e) {
        std::fprintf(stderr, "genbox: fatal - %s\n", rt::printable(e.what()).c_str());
        return e.exit_code();
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "genbox: fatal - error writing standard output: %s\n", std::strerror(errno));
        return 2;
    }
    return 0;
}
