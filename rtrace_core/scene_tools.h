// scene_tools.h: our genbox, gensky and xform as functions. Their tools (rtrace_core/tools/) are thin
// mains around them, and the scene reader runs a scene's "!genbox ... | xform ..." commands
// through them in the process instead of starting a shell and two programs (scene_lexer.h).
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace rt {

// genbox(1): argv as the tool gets it (argv[0] the program). Replaces `out` with what the tool
// writes on standard output; throws rt::Error where the tool fails (it prints "genbox: fatal -
// what()" and exits with exit_code()).
void genbox(const std::vector<std::string>& argv, std::string& out);

// gensky(1): the same for gensky (sky descriptions over lib/skybright.cal). Warnings go to
// stderr as the tool's do.
void gensky(const std::vector<std::string>& argv, std::string& out);

// xform(1): the same for xform, with `input` as its standard input (null: read std::cin) and
// tools_dir first on PATH for the !commands it runs. Warnings go to stderr as the tool's do.
// The text goes to `out` as it is made (an endless array is an endless stream, not a growing
// buffer); a write that fails is a system error.
void xform(const std::vector<std::string>& argv, const std::string* input, std::ostream& out,
           const std::string& tools_dir);
// Same, into a string (replaced; it holds what was made before a failure, too).
void xform(const std::vector<std::string>& argv, const std::string* input, std::string& out,
           const std::string& tools_dir);

} // namespace rt
