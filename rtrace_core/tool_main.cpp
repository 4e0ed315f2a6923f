// tool_main.cpp: error reporting for the tools' main(), as Radiance's error(): one line, exit
// 1/2/3.
#include "rtrace_core/tool_main.h"

#include "rtrace_core/error.h"

#include <cstdio>
#include <functional>
#include <new>
#include <string>

namespace rt {
namespace {

int guarded(const char* tool, const std::function<int()>& run) {
    try {
        return run();
    } catch (const Error& e) {
        std::string msg = e.what();
        for (const std::string& p : {std::string(tool) + ": ", std::string("fatal - ")})
            if (msg.rfind(p, 0) == 0) msg = msg.substr(p.size());
        std::fprintf(stderr, "%s: fatal - %s\n", tool, msg.c_str());
        return e.exit_code();
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "%s: fatal - out of memory\n", tool);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: internal error - %s\n", tool, e.what());
        return 3;
    }
}

} // namespace

int tool_main(const char* tool, int (*run)(int, char**), int argc, char** argv) {
    return guarded(tool, [&] { return run(argc, argv); });
}

int tool_main(const char* tool, int (*run)(const std::vector<std::string>&), int argc,
              char** argv) {
    return guarded(tool, [&] {
        std::vector<std::string> args(argv, argv + argc);
        if (!args.empty()) args[0] = tool;
        return run(args);
    });
}

void write_stdout(const std::string& data) {
    std::fwrite(data.data(), 1, data.size(), stdout);
    if (std::fflush(stdout) != 0 || std::ferror(stdout))
        throw system_error("error writing standard output");
}

} // namespace rt
