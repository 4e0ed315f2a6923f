// cal_parse.h: the parse tree of Radiance's function language (.cal files and expressions) and
// the parser that builds it.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace rt::cal {

// A place in a source: file (or a description such as `brightfunc "sky"`), line, column (1-based).
struct SrcLoc {
    std::shared_ptr<const std::string> file;
    int line = 0;
    int column = 0;
    std::string str() const; // "file:line:column"
};

// One node of an expression as written. Operator precedence is calcomp's: + - (left), * /
// (left), ^ (right), then unary - +, which binds tighter than ^ (so -x^2 is (-x)^2).
struct Ast {
    enum Kind { Num, Name, Chan, Call, Neg, Add, Sub, Mul, Div, Pow };
    Kind kind = Num;
    double num = 0;        // Num
    std::string name;      // Name, Call (the called name)
    int chan = 0;          // Chan ($n)
    std::vector<Ast> kids; // operands; a Call's arguments
    SrcLoc loc;
};

// One statement `name = expr;`, `name : expr;` (constant) or `f(a,b) = expr;`.
struct Definition {
    std::string name;
    bool is_function = false;
    std::vector<std::string> params;
    bool constant = false; // ':' rather than '='
    Ast body;
    SrcLoc loc;
};

// A parsed file: its definitions in order (a later definition of a name replaces an earlier one).
struct Unit {
    std::string file;
    std::vector<Definition> defs;
    const Definition* find(const std::string& name) const;
};

// Parses a whole .cal text; throws rt::Error (user) "file:line:column: what".
Unit parse_unit(const std::string& text, const std::string& file);
// Parses one expression (a pattern's argument); the whole text must be the expression.
Ast parse_expression(const std::string& text, const std::string& source);

// Expressions nested deeper than this are refused (keeps the recursive parser and evaluator
// within the stack).
constexpr int kMaxNesting = 200;

} // namespace rt::cal
