// xform.cpp: transform a Radiance scene description, as stock xform(1): -c -e -I -m -n -f,
// transforms -t -rx -ry -rz -s -mx -my -mz -i, arrays -a, files searched in RAYPATH.
// rt::xform() (scene_tools.h); the xform tool and the scene reader call it.
#include "rtrace_core/scene_tools.h"

#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/xform_math.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using Args = std::vector<std::string>;

const char* const kProgram = "xform";
const char* const kDefaultRaypath = ".:/usr/local/lib/ray";

// State shared by the invocations one command line turns into (arrays and -f run the whole
// program once per element, as stock xform calls main() again).
struct Context {
    std::string tools_dir;      // our folder, first on PATH for !commands
    int start_dir = -1;         // where we started; each input file may move us to its folder
    bool stdin_is_args = false; // "-f -" took standard input
    bool have_stdin = false;    // standard input read (and kept: arrays read it again)
    std::string stdin_text;
    const std::string* input = nullptr; // standard input given as text (null: std::cin)
};

// One invocation's options, after xform.c's main().
struct Options {
    rt::RecordXform rx;
    bool expand =
        true;  // run !commands and transform their output (-e, the default); -c copies them
    Args args; // the whole argument vector (args[0] is the program name)
    std::size_t xfa = 0, xac = 0; // the transform is args[xfa..xac); files follow
};

thread_local std::ostream* g_out = nullptr; // where rt::xform() writes, as it goes

// Written at once, not kept: "xform -a 100000000 ... | head" ends when its reader does.
void out(const std::string& s) {
    g_out->write(s.data(), static_cast<std::streamsize>(s.size()));
    if (!*g_out) throw rt::system_error("error writing standard output");
}

// Reals as stock xform prints them.
std::string real(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), " %18.12g", v);
    return buf;
}
std::string reals(const std::vector<double>& r, std::size_t from, std::size_t n) {
    std::string s;
    for (std::size_t k = from; k < from + n && k < r.size(); ++k)
        s += real(r[k]);
    return s;
}

std::string words_line(const std::vector<std::string>& w) {
    std::string s = std::to_string(w.size());
    for (const std::string& x : w)
        s += " " + rt::quote_word(x);
    return s + "\n";
}

// One record in stock xform's layout (points one to a line for geometry). Every real is written
// with 12 significant digits; stock writes dielectric, interface and mist reals with 6.
std::string format_record(const rt::RawRecord& r, rt::XformKind kind) {
    using K = rt::XformKind;
    std::string s =
        "\n" + rt::quote_word(r.modifier) + " " + r.type + " " + rt::quote_word(r.id) + "\n";
    const std::vector<double>& v = r.rargs;
    const std::string n = std::to_string(v.size());
    switch (kind) {
    case K::Alias:
        return s + "\t" + rt::quote_word(r.alias_of) + "\n"; // stock forgets the quotes here
    case K::Source:
    case K::Sphere:
    case K::Glow:
    case K::Dielectric:
        return s + "0\n0\n" + n + reals(v, 0, v.size()) + "\n";
    case K::Polygon:
        s += "0\n0\n" + n + "\n";
        for (std::size_t k = 0; k < v.size(); k += 3)
            s += reals(v, k, 3) + "\n";
        return s;
    case K::Cone:
    case K::Cylinder:
    case K::Ring:
        return s + "0\n0\n" + n + "\n" + reals(v, 0, 3) + "\n" + reals(v, 3, 3) + "\n" +
               reals(v, 6, v.size() - 6) + "\n";
    case K::Spot:
        s += "0\n0\n" + n + reals(v, 0, 4) + "\n";
        return s + "\t" + reals(v, 4, 3).substr(1) + "\n";
    case K::Interface:
        return s + "0\n0\n" + n + "\n" + reals(v, 0, 4).substr(1) + "\n" +
               reals(v, 4, 4).substr(1) + "\n";
    case K::Text:
        s += words_line(r.sargs) + "0\n" + n + "\n";
        s += reals(v, 0, 3) + "\n" + reals(v, 3, 3) + "\n" + reals(v, 6, 3);
        for (std::size_t k = 9; k < v.size(); ++k)
            s += (k % 3 == 0 ? "\n" : "") + real(v[k]);
        return s + "\n";
    case K::Mist:
    case K::Default:
    case K::AddXform:
        break;
    }
    s += words_line(r.sargs);
    s += std::to_string(r.iargs.size());
    for (const std::string& i : r.iargs)
        s += " " + i;
    return s + "\n" + n + reals(v, 0, v.size()) + "\n";
}

// Finds a scene file as Radiance's getpath() does: names starting "/", "./" or "../" are used as
// they are, others are looked for in each RAYPATH folder. Empty when none is readable; `err` is
// then the reason.
std::string find_scene_file(const std::string& name, int& err) {
    err = ENOENT;
    auto readable = [&](const std::string& p) {
        if (::access(p.c_str(), R_OK) == 0) return true;
        if (errno != ENOENT && err == ENOENT) err = errno;
        return false;
    };
    if (name[0] == '/' || name.rfind("./", 0) == 0 || name.rfind("../", 0) == 0)
        return readable(name) ? name : "";
    const char* env = std::getenv("RAYPATH");
    std::string path = env ? env : kDefaultRaypath;
    std::size_t pos = 0;
    for (;;) {
        std::size_t colon = path.find(':', pos);
        std::string dir =
            path.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
        std::string cand = dir.empty() ? name : (dir.back() == '/' ? dir : dir + "/") + name;
        if (readable(cand)) return cand;
        if (colon == std::string::npos) break;
        pos = colon + 1;
    }
    return "";
}

const std::string& read_stdin(Context& ctx) {
    if (ctx.stdin_is_args)
        throw rt::user_error("cannot use standard input both for -f - and for the scene");
    if (!ctx.have_stdin) {
        if (ctx.input)
            ctx.stdin_text = *ctx.input;
        else
            ctx.stdin_text.assign(std::istreambuf_iterator<char>(std::cin),
                                  std::istreambuf_iterator<char>());
        ctx.have_stdin = true;
    }
    return ctx.stdin_text;
}

// Transforms one input stream to standard output; `name` is how errors name it.
void transform_stream(std::istream& in, const std::string& name, const Options& o, Context& ctx) {
    long items = 0;
    rt::LexOptions lex;
    lex.tools_dir = ctx.tools_dir;
    lex.on_comment = [](const std::string& text, const rt::SourceLoc&) { out("#" + text + "\n"); };
    rt::RecordSink sink = [&](rt::RawRecord&& rec) {
        ++items;
        rt::transform_record(rec, o.rx);
        out(format_record(rec, rt::scene_type_info(rec.type)->kind));
    };
    lex.on_command = [&](const std::string& command, const rt::SourceLoc& at) {
        ++items;
        if (o.expand) {
            rt::lex_command_output(command, at, lex, sink);
            return;
        }
        // Copied: the transform is applied when the command is run, by a later xform -e.
        std::string s = "\n!" + command;
        if (o.xac > 1) {
            s += std::string(" | ") + kProgram + " -e";
            for (std::size_t i = 1; i < o.xac; ++i)
                if (i >= o.xfa || o.args[i] != "-c") s += " " + rt::quote_word(o.args[i]);
        }
        out(s + "\n");
    };
    rt::lex_scene(in, name, lex, sink);
    if (items == 0) std::fprintf(stderr, "%s: warning - %s: empty file\n", kProgram, name.c_str());
}

void transform_file(const std::string& file, const Options& o, Context& ctx) {
    if (file == "-") {
        std::istringstream ss(read_stdin(ctx));
        transform_stream(ss, "standard input", o, ctx);
        return;
    }
    int err;
    std::string path = find_scene_file(file, err);
    if (path.empty()) {
        errno = err;
        throw rt::system_error("cannot open scene file \"" + file + "\"");
    }
    if (path.rfind("./", 0) == 0) path.erase(0, 2);
    // Commands in a file run in the file's folder, so it can name its parts relative to itself.
    std::string open_as = path;
    std::size_t slash = path.rfind('/');
    if (o.expand && slash != std::string::npos) {
        std::string dir = slash == 0 ? "/" : path.substr(0, slash);
        if (::chdir(dir.c_str()) != 0)
            throw rt::system_error("cannot change directory to \"" + dir + "\"");
        open_as = path.substr(slash + 1);
    }
    std::ifstream f(open_as);
    if (!f) throw rt::system_error("cannot open scene file \"" + path + "\"");
    transform_stream(f, path, o, ctx);
    if (ctx.start_dir >= 0 && ::fchdir(ctx.start_dir) != 0)
        throw rt::system_error("cannot return to the starting directory");
}

void run(const Args& av, Context& ctx);

// -a N: the whole program once per element, "-a N" replaced by "-i k" and each -n name by
// name.k (a0, a1, ... without -n), as xform.c's doarray(). Later -a options nest inside.
void run_array(const Args& av, std::size_t ai, Context& ctx) {
    long n = 0;
    char* end = nullptr;
    if (ai + 1 < av.size()) n = std::strtol(av[ai + 1].c_str(), &end, 10);
    if (ai + 1 >= av.size() || *end != '\0' || n <= 0)
        throw rt::user_error("-a needs a positive count" + (ai + 1 < av.size()
                                                                ? ", found \"" + av[ai + 1] + "\""
                                                                : std::string()));
    Args nav = av;
    std::vector<std::size_t> names;
    std::string oldid;
    for (std::size_t i = 1; i < av.size(); ++i)
        if (av[i - 1] == "-n") {
            oldid = av[i];
            names.push_back(i);
        }
    const bool named = !names.empty();
    std::size_t count_at = ai + 1;
    if (!named) {
        nav.insert(nav.begin() + 1, {"-n", ""});
        names.push_back(2);
        count_at += 2;
    }
    nav[count_at - 1] = "-i";
    for (long k = 0; k < n; ++k) {
        std::string id = named ? oldid + "." + std::to_string(k) : "a" + std::to_string(k);
        for (std::size_t i : names)
            nav[i] = id;
        nav[count_at] = std::to_string(k);
        run(nav, ctx);
    }
}

// Splits one -f line into words: blanks separate, '"' or '\'' quote; a leading "!" and "xform "
// are dropped so a line may be a whole xform command.
Args split_arg_line(std::string line) {
    std::size_t p = 0;
    if (p < line.size() && line[p] == '!') ++p;
    if (line.compare(p, 6, "xform ") == 0) p += 6;
    Args w;
    while (p < line.size()) {
        while (p < line.size() && std::isspace(static_cast<unsigned char>(line[p])))
            ++p;
        if (p >= line.size()) break;
        std::string word;
        if (line[p] == '"' || line[p] == '\'') {
            char q = line[p++];
            while (p < line.size() && line[p] != q)
                word += line[p++];
            ++p;
        } else {
            while (p < line.size() && !std::isspace(static_cast<unsigned char>(line[p])))
                word += line[p++];
        }
        w.push_back(word);
    }
    return w;
}

// -f file: the program once per line of the file, the line's words put where "-f file" was and
// each element named name.k (i0, i1, ... without -n), as xform.c's doargf().
void run_arg_file(const Args& av, std::size_t fi, Context& ctx) {
    if (fi + 1 >= av.size() || (av[fi + 1][0] == '-' && av[fi + 1] != "-"))
        throw rt::user_error("-f needs an argument file");
    std::string text;
    const std::string& file = av[fi + 1];
    if (file == "-") {
        if (ctx.stdin_is_args || ctx.have_stdin)
            throw rt::user_error("cannot use standard input more than once");
        ctx.stdin_is_args = true;
        if (ctx.input)
            text = *ctx.input;
        else
            text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    } else {
        std::ifstream f(file);
        if (!f) throw rt::system_error("cannot open argument file \"" + file + "\"");
        text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    std::vector<std::string> lines;
    std::string line;
    for (std::size_t p = 0; p <= text.size(); ++p) {
        if (p == text.size() || text[p] == '\n') {
            if (!line.empty() && line.back() == '\\' && p < text.size()) { // continued
                line.back() = ' ';
                continue;
            }
            if (!line.empty() && line[0] != '#') lines.push_back(line);
            line.clear();
        } else {
            line += text[p];
        }
    }
    if (lines.empty()) throw rt::user_error("empty argument file \"" + file + "\"");
    for (std::size_t k = 0; k < lines.size(); ++k) {
        Args nav(av.begin(), av.begin() + fi);
        Args words = split_arg_line(lines[k]);
        nav.insert(nav.end(), words.begin(), words.end());
        nav.insert(nav.end(), av.begin() + fi + 2, av.end());
        std::size_t name_at = 0;
        for (std::size_t i = 2; i < nav.size(); ++i)
            if (nav[i - 1] == "-n") {
                name_at = i;
                break;
            }
        if (name_at)
            nav[name_at] += "." + std::to_string(k);
        else
            nav.insert(nav.begin() + 1, {"-n", "i" + std::to_string(k)});
        run(nav, ctx);
    }
}

std::string option_problem(const Args& av, std::size_t a) {
    const std::string& w = av[a];
    if ((w == "-m" || w == "-n") && a + 1 >= av.size())
        return w + (w == "-m" ? " needs a modifier name" : " needs a name");
    if (w == "-m" || w == "-n" || w == "-c" || w == "-e" || w == "-I")
        return "option " + w + " must come before the transform";
    return rt::transform_option_problem(av, a);
}

void run(const Args& av, Context& ctx) {
    for (std::size_t a = 1; a < av.size(); ++a)
        if (av[a] == "-f") return run_arg_file(av, a, ctx);
    for (std::size_t a = 1; a < av.size(); ++a)
        if (av[a] == "-a") return run_array(av, a, ctx);

    Options o;
    o.args = av;
    std::size_t a = 1;
    for (; a < av.size(); ++a) {
        const std::string& w = av[a];
        if (w == "-m" && a + 1 < av.size()) {
            if (o.rx.new_modifier.empty()) o.rx.new_modifier = av[a + 1];
            ++a;
        } else if (w == "-n" && a + 1 < av.size()) {
            const std::string& n = av[++a];
            o.rx.id_prefix = o.rx.id_prefix.empty() ? n : o.rx.id_prefix + "." + n;
        } else if (w == "-c") {
            o.expand = false;
        } else if (w == "-e") {
            o.expand = true;
        } else if (w == "-I") {
            o.rx.invert = !o.rx.invert;
        } else {
            break;
        }
    }
    o.xfa = a;
    a = rt::parse_transform(av, a, o.rx.xf);
    if (a < av.size() && av[a][0] == '-' && av[a] != "-")
        throw rt::user_error("bad argument: " + option_problem(av, a));
    o.xac = a;
    o.rx.xf_args.assign(av.begin() + o.xfa, av.begin() + o.xac);

    std::string header = "#";
    for (std::size_t i = 0; i < o.xac; ++i)
        header += " " + av[i];
    out(header + "\n");
    if (o.xac == av.size())
        transform_file("-", o, ctx);
    else
        for (std::size_t i = o.xac; i < av.size(); ++i)
            transform_file(av[i], o, ctx);
}

} // namespace

namespace rt {

void xform(const std::vector<std::string>& argv, const std::string* input, std::ostream& output,
           const std::string& tools_dir) {
    Args av = argv;
    if (av.empty()) av.push_back(kProgram);
    av[0] = kProgram; // as invoked through PATH, so headers and -c pipes do not depend on the path
    Context ctx;
    ctx.tools_dir = tools_dir;
    ctx.input = input;
    ctx.start_dir = ::open(".", O_RDONLY | O_DIRECTORY);
    // Whatever happens, back to where we started (an input file's folder may be current), and
    // to the caller's output: an xform's !commands may run another in this process.
    struct Restore {
        Context& c;
        std::ostream* caller_out;
        ~Restore() {
            g_out = caller_out;
            if (c.start_dir >= 0) {
                if (::fchdir(c.start_dir) != 0) { /* the directory is gone: nothing to return to */ }
                ::close(c.start_dir);
            }
        }
    } restore{ctx, g_out};
    g_out = &output;
    run(av, ctx);
}

void xform(const std::vector<std::string>& argv, const std::string* input, std::string& output,
           const std::string& tools_dir) {
    std::ostringstream os;
    struct Keep { // what was written before a failure, too
        std::ostringstream& os;
        std::string& output;
        ~Keep() { output = os.str(); }
    } keep{os, output};
    xform(argv, input, os, tools_dir);
}

} // namespace rt
