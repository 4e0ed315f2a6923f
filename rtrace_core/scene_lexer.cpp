// scene_lexer.cpp: tokenizer for Radiance scene files, after readobj.c's rules (comments and
// commands are recognised only where a record may start; words may be quoted, as stock's fgetword()).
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
#include <csignal>
#include <limits.h>
#include <sstream>
#include <sys/prctl.h>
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
    // Reads a word; empty at end of input. As stock's fgetword(), single or double quotes
    // anywhere in it group blanks (the quotes themselves are dropped): 'a + b' and x"1 2" are
    // one word each.
    bool word(std::string& w, int& at_line) {
        w.clear();
        int c = skip_space();
        at_line = line_;
        if (c == EOF) return false;
        int quote = 0, quote_line = line_;
        while ((c = peek()) != EOF && (quote || !std::isspace(c))) {
            get();
            if (c == quote) {
                quote = 0;
            } else if (!quote && (c == '"' || c == '\'')) {
                quote = c;
                quote_line = line_;
            } else {
                w.push_back(static_cast<char>(c));
            }
        }
        if (quote) throw user_error(name_, quote_line, "unterminated quoted string");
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

// A real number as Radiance writes one (fskip() in words.c): sign, digits with an optional point,
// an optional exponent; no hexadecimal ("0x10"), "inf" or "nan", which strtod() would take.
bool is_real_syntax(const std::string& w) {
    size_t i = 0;
    const auto digit = [&](size_t k) { return k < w.size() && std::isdigit(static_cast<unsigned char>(w[k])); };
    if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
    size_t digits = 0;
    while (digit(i))
        ++i, ++digits;
    if (i < w.size() && w[i] == '.') {
        ++i;
        while (digit(i))
            ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
        ++i;
        if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
        if (!digit(i)) return false;
        while (digit(i))
            ++i;
    }
    return i == w.size();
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

// The !commands whose output is being read, outermost first: this thread's, after those of the
// processes above (a qsr tool run by a !command learns its parents' from the environment). A
// scene that includes itself ("!cat self.rad", "!xform self.rad") ends at kMaxCommandDepth with
// the chain in the error, instead of growing until memory or processes run out.
const char* const kNestVariable = "QSR_COMMAND_NEST";

std::vector<std::string>& command_nest() {
    thread_local std::vector<std::string> nest = [] {
        std::vector<std::string> n;
        if (const char* env = std::getenv(kNestVariable)) {
            std::string e = env, entry;
            for (char c : e) {
                if (c != '\n') {
                    entry += c;
                } else if (!entry.empty()) {
                    n.push_back(entry);
                    entry.clear();
                }
            }
            if (!entry.empty()) n.push_back(entry);
        }
        return n;
    }();
    return nest;
}

// The names lex_command_output() gives the outputs it is reading now, innermost last.
std::vector<std::string>& output_names() {
    thread_local std::vector<std::string> names;
    return names;
}

// One level of the chain, as the error shows it: where the command is (in the output of the
// level above: "its output"), and the command.
std::string nest_entry(const std::string& command, const SourceLoc& where) {
    const auto& outs = output_names();
    const bool inner = !outs.empty() && outs.back() == where.file;
    std::string e = (inner ? "its output:" + std::to_string(where.line) : where.str()) + ": !" + command;
    if (e.size() > 240) e = e.substr(0, 237) + "...";
    for (char& c : e)
        if (c == '\n') c = ' ';
    return e;
}

// The chain for the error: each level once, a run of equal levels (a file including itself)
// with its count.
std::string chain_text(const std::vector<std::string>& nest) {
    std::string s;
    for (size_t i = 0; i < nest.size();) {
        size_t j = i;
        while (j < nest.size() && nest[j] == nest[i])
            ++j;
        s += (s.empty() ? "" : ", then ") + nest[i];
        if (j - i > 1) s += " (" + std::to_string(j - i) + " times)";
        i = j;
    }
    return s;
}

// Single quotes for the shell.
std::string shell_quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The process group of the command running now (0: none), for the signal handler.
volatile sig_atomic_t g_command_group = 0;
struct sigaction g_previous[NSIG];
const int kForwarded[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// A signal while a command runs: its whole process group goes first, then the signal takes its
// previous course (by default this process ends too).
void on_command_signal(int sig) {
    const pid_t g = g_command_group;
    if (g > 0) ::kill(-g, SIGKILL);
    ::sigaction(sig, &g_previous[sig], nullptr);
    ::raise(sig);
}

// The guard's end: its whole group (itself, the shell and all they started).
void on_guard_signal(int) { ::kill(0, SIGKILL); }

// The child that leads the command's process group and guards it: it runs the shell, passes on
// its exit status, and kills the group when the process that started it dies (PR_SET_PDEATHSIG:
// even killed outright, that process cannot clean up itself). Only async-signal-safe calls: the
// caller may have threads.
[[noreturn]] void guard_command(const char* shell_command, int out_fd, int unused_fd, pid_t parent) {
    ::setpgid(0, 0);
    struct sigaction sa {};
    sa.sa_handler = on_guard_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : kForwarded)
        ::sigaction(s, &sa, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::kill(0, SIGKILL); // died before the guard was set
    ::close(unused_fd);
    const pid_t sh = ::fork();
    if (sh == 0) {
        struct sigaction dfl {};
        dfl.sa_handler = SIG_DFL;
        sigemptyset(&dfl.sa_mask);
        for (int s : kForwarded)
            ::sigaction(s, &dfl, nullptr);
        if (out_fd != 1) {
            ::dup2(out_fd, 1);
            ::close(out_fd);
        }
        ::execl("/bin/sh", "sh", "-c", shell_command, static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::close(out_fd);
    if (sh < 0) ::_exit(126);
    int st = 0;
    while (::waitpid(sh, &st, 0) < 0)
        if (errno != EINTR) ::_exit(126);
    ::_exit(WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
}

// A command in a process group of its own (guard_command() leads it), read to its end. The group
// is killed whatever happens: the command ends (what it left running), an error, a signal that
// ends this process; and by the guard when this process is killed outright.
class CommandProcess {
  public:
    CommandProcess(const std::string& shell_command, const std::string& command, const SourceLoc& where)
        : command_(command), where_(where) {
        int fds[2];
        if (::pipe(fds) != 0) throw system_error(where.str() + ": cannot run command \"" + command + "\"");
        std::fflush(nullptr);
        const pid_t parent = ::getpid();
        pid_ = ::fork();
        if (pid_ == 0) guard_command(shell_command.c_str(), fds[1], fds[0], parent);
        ::close(fds[1]);
        if (pid_ < 0) {
            ::close(fds[0]);
            throw system_error(where.str() + ": cannot run command \"" + command + "\"");
        }
        ::setpgid(pid_, pid_); // here too, so that the group exists before it is signalled
        fd_ = fds[0];
        g_command_group = pid_;
        struct sigaction sa {};
        sa.sa_handler = on_command_signal;
        sigemptyset(&sa.sa_mask);
        for (int s : kForwarded)
            ::sigaction(s, &sa, &g_previous[s]);
    }
    ~CommandProcess() {
        if (fd_ >= 0) ::close(fd_);
        if (pid_ > 0) reap();
    }
    std::string read_all() {
        std::string out;
        char buf[65536];
        for (;;) {
            ssize_t n = ::read(fd_, buf, sizeof buf);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw system_error(where_.str() + ": cannot read the output of \"" + command_ + "\"");
            if (n == 0) break;
            out.append(buf, static_cast<size_t>(n));
        }
        return out;
    }
    // The command's exit status (128 + signal when killed).
    int wait() {
        ::close(fd_);
        fd_ = -1;
        return reap();
    }

  private:
    std::string command_;
    SourceLoc where_;
    pid_t pid_ = -1;
    int fd_ = -1;

    // Waits for the guard; while it is a zombie its number still names the group, which is then
    // killed with whatever the command left running; the signal handlers go back as they were.
    int reap() {
        siginfo_t info{};
        while (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
        }
        ::kill(-pid_, SIGKILL);
        int st = 0;
        while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
        }
        for (int s : kForwarded)
            ::sigaction(s, &g_previous[s], nullptr);
        g_command_group = 0;
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
};

} // namespace

std::string run_scene_command(const std::string& command, const SourceLoc& where,
                              const std::string& tools_dir) {
    std::string fast;
    if (run_in_process(command, tools_dir, fast)) return fast;
    std::string full = command;
    if (!tools_dir.empty()) full = "PATH='" + tools_dir + "':\"$PATH\"; " + full;
    const std::vector<std::string>& nest = command_nest();
    if (!nest.empty()) {
        std::string text;
        for (const std::string& e : nest)
            text += e + "\n";
        full = std::string(kNestVariable) + "=" + shell_quoted(text) + "; export " + kNestVariable + "; " + full;
    }
    CommandProcess p(full, command, where);
    std::string out = p.read_all();
    const int code = p.wait();
    if (code != 0)
        throw user_error(where.file, where.line,
                         "command failed (exit status " + std::to_string(code) + "): " + command);
    return out;
}

void lex_command_output(const std::string& command, const SourceLoc& where, const LexOptions& opt,
                        const RecordSink& sink) {
    std::vector<std::string>& nest = command_nest();
    nest.push_back(nest_entry(command, where));
    struct Pop {
        std::vector<std::string>& n;
        ~Pop() { n.pop_back(); }
    } pop{nest};
    if (nest.size() > static_cast<size_t>(kMaxCommandDepth))
        throw user_error("!commands nested more than " + std::to_string(kMaxCommandDepth) +
                             " deep (does a file include itself?): " + chain_text(nest));
    std::string out = run_scene_command(command, where, opt.tools_dir);
    std::istringstream ss(out);
    const std::string name = where.str() + ": output of \"!" + command + "\"";
    output_names().push_back(name);
    struct PopName {
        ~PopName() { output_names().pop_back(); }
    } pop_name;
    lex_scene(ss, name, opt, sink);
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
            lex_command_output(cmd, at, opt, sink);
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
            if (!is_real_syntax(w) || end == w.c_str() || *end != '\0' || !std::isfinite(v))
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
