// tool_main.h: the one way a qsr tool's main() turns errors into a message and an exit status.
#pragma once
#include <string>
#include <vector>

namespace rt {

// Runs run(argc, argv) and returns its status; an rt::Error becomes "tool: fatal - what" on stderr
// and its exit code (1 user, 2 system, 3 internal), running out of memory exit 2, any other
// exception "tool: internal error - what" and exit 3.
int tool_main(const char* tool, int (*run)(int, char**), int argc, char** argv);
// The same for a run that takes the command line's words, the first replaced by the tool's name
// (as the command lines in headers record it).
int tool_main(const char* tool, int (*run)(const std::vector<std::string>&), int argc,
              char** argv);

// Writes data on standard output and flushes it; throws rt::Error (System) "error writing
// standard output: why" when that fails.
void write_stdout(const std::string& data);

} // namespace rt
