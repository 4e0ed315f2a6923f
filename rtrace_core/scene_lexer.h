// scene_lexer.h: Radiance scene-language records (modifier type id + three argument lists),
// comments and !commands.
#pragma once
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace rt {

struct SourceLoc {
    std::string file;
    int line = 0;
    std::string str() const { return file + ":" + std::to_string(line); }
};

// One record as written: "modifier type identifier" then strings, integers and reals, or an alias
// ("modifier alias newid oldid"). Numbers are kept as text too so filters (xform) can echo them.
struct RawRecord {
    std::string modifier, type, id;
    std::string alias_of; // type == "alias" only
    std::vector<std::string> sargs;
    std::vector<std::string> iargs;
    std::vector<double> rargs;
    std::vector<std::string> rarg_text;
    SourceLoc loc;
    // Its object number as oconv counts objects: in the octree it came from, or (scene files)
    // in the order read, modifiers included (stock's order, for ties); -1 otherwise.
    int64_t object = -1;
    bool is_alias() const { return type == "alias"; }
};

struct LexOptions {
    // Folder put first on PATH for !commands, so our genbox/xform win over anything else.
    std::string tools_dir;
    // When set, a !command is passed here instead of being run (xform without -e uses this).
    std::function<void(const std::string& command, const SourceLoc& where)> on_command;
    // Comment lines are passed here when set (xform echoes them).
    std::function<void(const std::string& comment, const SourceLoc& where)> on_comment;
};

using RecordSink = std::function<void(RawRecord&&)>;

// Lexes a stream; `name` appears in every error ("name:line: ..."). Throws rt::Error.
void lex_scene(std::istream& in, const std::string& name, const LexOptions& opt,
               const RecordSink& sink);
// Lexes a file; "-" reads standard input.
void lex_scene_file(const std::string& path, const LexOptions& opt, const RecordSink& sink);
// Runs a shell command (tools_dir first on PATH) in a process group of its own and returns its
// standard output; a failing command is a user error at `where`. Whatever the command started is
// killed when it ends, when this process gets a signal that ends it, or when this process dies
// (also killed outright: the group's leader watches this process).
std::string run_scene_command(const std::string& command, const SourceLoc& where,
                              const std::string& tools_dir);

// How deep !commands may nest (a command's output running commands, also through a qsr tool
// the command runs, such as "!xform part.rad"): deeper is an error that shows the chain.
constexpr int kMaxCommandDepth = 64;
// Runs `command` (the !command at `where`) and lexes its output with `opt`, one level deeper.
void lex_command_output(const std::string& command, const SourceLoc& where, const LexOptions& opt,
                        const RecordSink& sink);

// Radiance's word quoting for output: quotes a word holding blanks.
std::string quote_word(const std::string& w);
// Folder of the running executable (for finding sibling tools such as genbox and xform).
std::string executable_dir();

} // namespace rt
