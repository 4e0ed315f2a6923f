// scene_lexer.cpp: tokenizer for Radiance scene files, after readobj.c's rules (comments and
// commands are recognised only where a record may start; words may be double-quoted).
#include "rtrace_core/scene_lexer.h"

#include "rtrace_core/scene_tools.h"

#include "rtrace_core/error.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace rt {
namespace {

class Reader {
  public:
    Reader(std::istream& in, const std::string& name) : in_(in), name_(name) {}

    int peek() { return in_.peek(); }
    int get() {
        int c = in_.get();
        if (c == '\n') ++line_;
        return c;
    }
    int line() const { return line_; }
    int last_word_line() const { return last_word_line_; }
    const std::string& name() const { return name_; }

    // Skips blanks; returns the next character without consuming it (EOF at end).
    int skip_space() {
        int c;
        while ((c = peek()) != EOF && std::isspace(c))
            get();
        return c;
    }
    // Reads a word (double quotes group blanks); empty at end of input.
    bool word(std::string& w, int& at_line) {
        w.clear();
        int c = skip_space();
        at_line = line_;
        if (c == EOF) return false;
        if (c == '"') {
            get();
            while ((c = get()) != EOF && c != '"')
                w.push_back(static_cast<char>(c));
            if (c == EOF) throw user_error(name_, at_line, "unterminated quoted string");
            return true;
        }
        while ((c = peek()) != EOF && !std::isspace(c))
            w.push_back(static_cast<char>(get()));
        last_word_line_ = at_line;
        return true;
    }
    // Rest of the line, with backslash-newline continuations joined.
    std::string rest_of_line(bool join_continued = true) {
        std::string s;
        int c;
        while ((c = get()) != EOF) {
            if (c == '\n') {
                if (join_continued && !s.empty() && s.back() == '\\') {
                    s.back() = ' ';
                    continue;
                }
                break;
            }
            s.push_back(static_cast<char>(c));
        }
        return s;
    }

  private:
    std::istream& in_;
    std::string name_;
    int line_ = 1;
    int last_word_line_ = 1;
};

std::string need_word(Reader& r, const char* what, int start_line) {
    std::string w;
    int l;
    if (!r.word(w, l))
        throw user_error(r.name(), r.last_word_line(),
                         std::string("unexpected end of file (missing ") + what +
                             " of the record begun at line " + std::to_string(start_line) + ")");
    return w;
}

long need_count(Reader& r, const char* what, int start_line) {
    std::string w = need_word(r, what, start_line);
    char* end = nullptr;
    errno = 0;
    long n = std::strtol(w.c_str(), &end, 10);
    if (*end != '\0' || n < 0 || n > 100000000 || errno)
        throw user_error(r.name(), r.line(), std::string("bad ") + what + " \"" + w + "\"");
    return n;
}

} // namespace

std::string executable_dir() {
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
    if (n <= 0) return ".";
    buf[n] = '\0';
    std::string p(buf);
    auto slash = p.rfind('/');
    return slash == std::string::npos ? "." : p.substr(0, slash);
}

std::string quote_word(const std::string& w) {
    for (char c : w)
        if (std::isspace(static_cast<unsigned char>(c))) return "\"" + w + "\"";
    return w.empty() ? "\"\"" : w;
}

namespace {

// A command's words when it is plain words of letters, digits and _.,+-/=:@%^ only (nothing the
// shell would expand, quote or redirect), split at one "|"; false otherwise.
bool plain_pipeline(const std::string& command, std::vector<std::vector<std::string>>& stages) {
    stages.assign(1, {});
    std::string word;
    auto end_word = [&] {
        if (!word.empty()) stages.back().push_back(word);
        word.clear();
    };
    for (char c : command) {
        if (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_.,+-/=:@%^", c)) {
            word += c;
        } else if (c == ' ' || c == '\t') {
            end_word();
        } else if (c == '|') {
            end_word();
            if (stages.back().empty() || stages.size() == 2) return false;
            stages.emplace_back();
        } else {
            return false;
        }
    }
    end_word();
    return !stages.back().empty();
}

// "genbox ...", "genbox ... | xform ..." and "gensky ..." with our own tools first on PATH: run
// in this process (rt::genbox, rt::xform, rt::gensky), as the shell would run them but without starting
// three processes (3-4 ms a command: the room scene's 83 took 0.3 s). False where the command
// is anything else, or fails: the shell then runs it, so its errors are exactly the shell's.
bool run_in_process(const std::string& command, const std::string& tools_dir, std::string& out) {
    std::vector<std::vector<std::string>> st;
    if (tools_dir.empty() || !plain_pipeline(command, st)) return false;
    if (st.size() == 1 && st[0][0] == "gensky") {
        if (::access((tools_dir + "/gensky").c_str(), X_OK) != 0) return false;
        try {
            gensky(st[0], out);
            return true;
        } catch (const Error&) {
            return false;
        }
    }
    if (st[0][0] != "genbox") return false;
    if (st.size() == 2 && st[1][0] != "xform") return false;
    for (const auto& s : st)
        if (::access((tools_dir + "/" + s[0]).c_str(), X_OK) != 0) return false;
    try {
        std::string box;
        genbox(st[0], box);
        if (st.size() == 1) {
            out = std::move(box);
            return true;
        }
        xform(st[1], &box, out, tools_dir);
        return true;
    } catch (const Error&) {
        return false;
    }
}

} // namespace

std::string run_scene_command(const std::string& command, const SourceLoc& where,
                              const std::string& tools_dir) {
    std::string fast;
    if (run_in_process(command, tools_dir, fast)) return fast;
    std::string full = command;
    if (!tools_dir.empty()) full = "PATH='" + tools_dir + "':\"$PATH\"; " + command;
    std::fflush(nullptr);
    FILE* p = ::popen(full.c_str(), "r");
    if (!p) throw system_error(where.str() + ": cannot run command \"" + command + "\"");
    std::string out;
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0)
        out.append(buf, n);
    int status = ::pclose(p);
    if (status == -1) throw system_error(where.str() + ": cannot run command \"" + command + "\"");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        throw user_error(where.file, where.line,
                         "command failed (exit status " + std::to_string(code) + "): " + command);
    }
    return out;
}

void lex_scene(std::istream& in, const std::string& name, const LexOptions& opt,
               const RecordSink& sink) {
    Reader r(in, name);
    for (;;) {
        int c = r.skip_space();
        if (c == EOF) break;
        if (c == '#') {
            SourceLoc at{name, r.line()};
            r.get();
            std::string text = r.rest_of_line(false);
            if (opt.on_comment) opt.on_comment(text, at);
            continue;
        }
        if (c == '!') {
            SourceLoc at{name, r.line()};
            r.get();
            std::string cmd = r.rest_of_line();
            if (opt.on_command) {
                opt.on_command(cmd, at);
                continue;
            }
            std::string out = run_scene_command(cmd, at, opt.tools_dir);
            std::istringstream ss(out);
            lex_scene(ss, at.str() + ": output of \"!" + cmd + "\"", opt, sink);
            continue;
        }
        RawRecord rec;
        int l;
        r.word(rec.modifier, l);
        rec.loc = {name, l};
        rec.type = need_word(r, "type", l);
        rec.id = need_word(r, "identifier", l);
        if (rec.type == "alias") {
            rec.alias_of = need_word(r, "aliased identifier", l);
            sink(std::move(rec));
            continue;
        }
        long ns = need_count(r, "string argument count", l);
        for (long i = 0; i < ns; ++i)
            rec.sargs.push_back(need_word(r, "string argument", l));
        long ni = need_count(r, "integer argument count", l);
        for (long i = 0; i < ni; ++i)
            rec.iargs.push_back(need_word(r, "integer argument", l));
        long nr = need_count(r, "real argument count", l);
        for (long i = 0; i < nr; ++i) {
            std::string w = need_word(r, "real argument", l);
            char* end = nullptr;
            double v = std::strtod(w.c_str(), &end);
            if (end == w.c_str() || *end != '\0' || !std::isfinite(v))
                throw user_error(name, r.line(),
                                 "bad real argument \"" + w + "\" for " + rec.type + " \"" +
                                     rec.id + "\"");
            rec.rargs.push_back(v);
            rec.rarg_text.push_back(w);
        }
        sink(std::move(rec));
    }
}

void lex_scene_file(const std::string& path, const LexOptions& opt, const RecordSink& sink) {
    if (path == "-") {
        lex_scene(std::cin, "<stdin>", opt, sink);
        return;
    }
    std::ifstream f(path);
    if (!f)
        throw Error(ErrorKind::User, std::string("cannot open scene file \"") + path +
                                         "\": " + std::strerror(errno));
    lex_scene(f, path, opt, sink);
}

} // namespace rt
