// cal_parse.cpp: recursive-descent parser for calcomp's grammar (statements, expressions,
// numbers, names with context marks, {nested} comments), with file:line:column errors.
#include "rtrace_core/cal/cal_parse.h"

#include "rtrace_core/error.h"

#include <cctype>
#include <cstdlib>

namespace rt::cal {

std::string SrcLoc::str() const {
    return (file ? *file : std::string("?")) + ":" + std::to_string(line) + ":" +
           std::to_string(column);
}

const Definition* Unit::find(const std::string& name) const {
    const Definition* found = nullptr;
    for (const auto& d : defs)
        if (d.name == name) found = &d;
    return found;
}

namespace {

bool is_id_char(int c) {
    return std::isalnum(c) || c == '_' || c == '.' || c == '`';
}

class Parser {
  public:
    Parser(const std::string& text, const std::string& file)
        : s_(text), file_(std::make_shared<const std::string>(file)) {
        skip();
    }

    Unit unit() {
        Unit u;
        u.file = *file_;
        while (!at_end()) {
            if (peek() == ';') { // empty statement
                advance();
                skip();
                continue;
            }
            u.defs.push_back(definition());
            if (!at_end()) {
                if (is_foreign_operator(peek()) && peek() != '=') unexpected();
                if (peek() != ';') fail("';' expected");
                advance();
                skip();
            }
        }
        return u;
    }

    Ast whole_expression() {
        Ast e = sum();
        if (!at_end()) unexpected();
        return e;
    }

  private:
    const std::string& s_;
    std::shared_ptr<const std::string> file_;
    std::size_t pos_ = 0;
    int line_ = 1, col_ = 1;
    int depth_ = 0;

    bool at_end() const { return pos_ >= s_.size(); }
    int peek() const { return at_end() ? -1 : static_cast<unsigned char>(s_[pos_]); }
    void advance() {
        if (s_[pos_] == '\n') {
            ++line_;
            col_ = 1;
        } else {
            ++col_;
        }
        ++pos_;
    }
    static bool is_foreign_operator(int c) {
        return c == '<' || c == '>' || c == '!' || c == '&' || c == '|' || c == '=';
    }
    [[noreturn]] void unexpected() const {
        int c = peek();
        if (c < 0) fail("unexpected end of input");
        std::string what = "unexpected character";
        if (std::isprint(c)) what += std::string(" '") + static_cast<char>(c) + "'";
        if (is_foreign_operator(c))
            what += " (no comparison or logical operators: use if(), and(), or(), not())";
        fail(what);
    }
    SrcLoc here() const { return SrcLoc{file_, line_, col_}; }
    [[noreturn]] void fail(const std::string& what) const { fail_at(here(), what); }
    [[noreturn]] static void fail_at(const SrcLoc& at, const std::string& what) {
        throw Error(ErrorKind::User, at.str() + ": " + what);
    }

    // Skips white space and comments; comments are {braced} and nest.
    void skip() {
        for (;;) {
            while (!at_end() && std::isspace(peek()))
                advance();
            if (peek() != '{') return;
            SrcLoc open = here();
            int level = 0;
            do {
                if (at_end()) fail_at(open, "'}' expected (comment not closed)");
                if (peek() == '{') ++level;
                if (peek() == '}') --level;
                advance();
            } while (level > 0);
        }
    }

    std::string name() {
        std::string n;
        while (!at_end() && is_id_char(peek())) {
            n += static_cast<char>(peek());
            advance();
        }
        skip();
        return n;
    }

    // Numbers as calcomp reads them: digits, an optional fraction, an optional exponent.
    // Anything glued to the end (0x10, 1e5q) is refused rather than read as two tokens.
    double number() {
        SrcLoc at = here();
        std::string t;
        auto digits = [&] {
            while (std::isdigit(peek())) {
                t += static_cast<char>(peek());
                advance();
            }
        };
        digits();
        if (peek() == '.') {
            t += '.';
            advance();
            if (t == "." && !std::isdigit(peek())) fail_at(at, "badly formed number");
            digits();
        }
        if (peek() == 'e' || peek() == 'E') {
            t += 'e';
            advance();
            if (peek() == '-' || peek() == '+') {
                t += static_cast<char>(peek());
                advance();
            }
            if (!std::isdigit(peek())) fail_at(at, "missing exponent");
            digits();
        }
        if (is_id_char(peek())) fail_at(at, "badly formed number");
        skip();
        return std::strtod(t.c_str(), nullptr);
    }

    Definition definition() {
        Definition d;
        d.loc = here();
        if (peek() == '$') fail("illegal variable name (output channels $n = ... are rcalc's)");
        if (!std::isalpha(peek()) && peek() != '`') fail("illegal variable name");
        d.name = name();
        if (peek() == '(') {
            d.is_function = true;
            do {
                advance();
                skip();
                SrcLoc at = here();
                if (!std::isalpha(peek())) fail("illegal parameter name");
                std::string p = name();
                if (p.find('`') != std::string::npos) fail_at(at, "illegal parameter name");
                d.params.push_back(p);
            } while (peek() == ',');
            if (peek() != ')') fail("')' expected");
            advance();
            skip();
        }
        if (peek() != '=' && peek() != ':') fail("'=' or ':' expected");
        d.constant = peek() == ':';
        advance();
        skip();
        d.body = sum();
        return d;
    }

    struct Nest {
        Parser& p;
        explicit Nest(Parser& pp) : p(pp) {
            if (++p.depth_ > kMaxNesting) p.fail("expression nested too deeply");
        }
        ~Nest() { --p.depth_; }
    };

    static Ast binary(Ast::Kind k, Ast a, Ast b, const SrcLoc& at) {
        Ast n;
        n.kind = k;
        n.loc = at;
        n.kids.push_back(std::move(a));
        n.kids.push_back(std::move(b));
        return n;
    }

    Ast sum() { // E1 -> E1 (+|-) E2 | E2
        Nest nest(*this);
        Ast a = product();
        while (peek() == '+' || peek() == '-') {
            SrcLoc at = here();
            Ast::Kind k = peek() == '+' ? Ast::Add : Ast::Sub;
            advance();
            skip();
            a = binary(k, std::move(a), product(), at);
        }
        return a;
    }
    Ast product() { // E2 -> E2 (*|/) E3 | E3
        Ast a = power();
        while (peek() == '*' || peek() == '/') {
            SrcLoc at = here();
            Ast::Kind k = peek() == '*' ? Ast::Mul : Ast::Div;
            advance();
            skip();
            a = binary(k, std::move(a), power(), at);
        }
        return a;
    }
    Ast power() { // E3 -> E4 ^ E3 | E4
        Ast a = unary();
        if (peek() != '^') return a;
        SrcLoc at = here();
        advance();
        skip();
        Nest nest(*this);
        return binary(Ast::Pow, std::move(a), power(), at);
    }
    Ast unary() { // E4 -> - E5 | + E5 | E5
        if (peek() == '-') {
            SrcLoc at = here();
            advance();
            skip();
            Ast n;
            n.kind = Ast::Neg;
            n.loc = at;
            n.kids.push_back(primary());
            return n;
        }
        if (peek() == '+') {
            advance();
            skip();
        }
        return primary();
    }
    Ast primary() { // E5 -> (E1) | $N | name | name(E1, ...) | number
        Ast n;
        n.loc = here();
        int c = peek();
        if (c == '(') {
            advance();
            skip();
            Ast e = sum();
            if (peek() != ')') fail("')' expected");
            advance();
            skip();
            return e;
        }
        if (c == '$') {
            advance();
            n.kind = Ast::Chan;
            if (!std::isdigit(peek())) fail("channel number expected after '$'");
            while (std::isdigit(peek())) {
                if (n.chan > 100000) fail("channel number too large");
                n.chan = n.chan * 10 + (peek() - '0');
                advance();
            }
            skip();
            return n;
        }
        if (c >= 0 && (std::isalpha(c) || c == '`')) {
            n.kind = Ast::Name;
            n.name = name();
            if (peek() == '(') {
                n.kind = Ast::Call;
                Nest nest(*this);
                do {
                    advance();
                    skip();
                    n.kids.push_back(sum());
                } while (peek() == ',');
                if (peek() != ')') fail("')' expected");
                advance();
                skip();
            }
            return n;
        }
        if (c >= 0 && (std::isdigit(c) || c == '.')) {
            n.kind = Ast::Num;
            n.num = number();
            return n;
        }
        unexpected();
    }
};

} // namespace

Unit parse_unit(const std::string& text, const std::string& file) {
    return Parser(text, file).unit();
}

Ast parse_expression(const std::string& text, const std::string& source) {
    return Parser(text, source).whole_expression();
}

} // namespace rt::cal
