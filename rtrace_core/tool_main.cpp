// tool_main.cpp: error reporting for the tools' main(), as Radiance's error(): one line, exit
// 1/2/3.
#include "rtrace_core/tool_main.h"

#include "rtrace_core/error.h"

#include <cstdio>
#include <new>
#include <string>

namespace rt {

int tool_main(const char* tool, int (*run)(int, char**), int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const Error& e) {
        std::string msg = e.what();
        for (const std::string& p : {std::string(tool) + ": ", std::string("fatal - ")})
            if (msg.rfind(p, 0) == 0) msg = msg.substr(p.size());
        std::fprintf(stderr, "%s: fatal - %s\n", tool, printable(msg, true).c_str());
        return e.exit_code();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "%s: fatal - out of memory\n", tool);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: internal error - %s\n", tool, printable(e.what()).c_str());
        return 3;
    }
}

} // namespace rt
