// cal_language_test.cpp: parsing, linking, folding and evaluation of the function language.
#include "rtrace_core/cal/cal_files.h"
#include "rtrace_core/cal/cal_program.h"
#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

using namespace rt::cal;

namespace {
// Compiles `expr` against `defs` (a file) and the repository's rayinit.cal.
Program compile(const std::string& defs, const std::string& expr, CompileOptions opt = {}) {
    static Unit global =
        parse_unit(read_text_file(QSR_SOURCE_DIR "/lib/rayinit.cal"), "rayinit.cal");
    Unit file = parse_unit(defs, "test.cal");
    return Program::compile(&global, {&file}, {parse_expression(expr, "expr")}, opt);
}
double value(const std::string& defs, const std::string& expr, CompileOptions opt = {}) {
    Program p = compile(defs, expr, opt);
    Context c;
    return p.eval(c, 0);
}
double value(const std::string& expr) {
    return value("", expr);
}
std::string error_of(const std::string& defs, const std::string& expr) {
    try {
        value(defs, expr);
    } catch (const rt::Error& e) {
        return e.what();
    }
    return "(no error)";
}
} // namespace

// Stock rcalc gives the same for -2^2 (4), 2^3^2 (512), 10-4-3 (3) and select(0,5,6,7) (3).
TEST_CASE("operators have calcomp's precedence and associativity", "[cal]") {
    CHECK(value("1+2*3") == 7);
    CHECK(value("2^3^2") == 512); // right-associative
    CHECK(value("-2^2") == 4);    // unary minus binds tighter than ^
    CHECK(value("2^-1") == 0.5);
    CHECK(value("8/4/2") == 1); // left-associative
    CHECK(value("10-4-3") == 3);
    CHECK(value("+3 - -2") == 5);
    CHECK(value("(1+2)*3") == 9);
    CHECK(value(" 1 {a {nested} comment} + 1") == 2);
}

TEST_CASE("numbers in stock's forms and hexadecimal or glued names refused", "[cal]") {
    CHECK(value("1.5e2") == 150);
    CHECK(value(".5") == 0.5);
    CHECK(value("5.") == 5);
    CHECK(value("2E-1") == Approx(0.2));
    CHECK(error_of("", "0x10") == "expr:1:1: badly formed number");
    CHECK(error_of("", "1e") == "expr:1:1: missing exponent");
    CHECK(error_of("", "3 + .") == "expr:1:5: badly formed number");
}

TEST_CASE("parse errors carry file:line:column and say what", "[cal]") {
    auto parse_error = [](const std::string& text) {
        try {
            parse_unit(text, "f.cal");
        } catch (const rt::Error& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    CHECK(parse_error("x = 1;\ny = (2 + 3;\n") == "f.cal:2:11: ')' expected");
    CHECK(parse_error("x = 1\ny = 2;") == "f.cal:2:1: ';' expected");
    CHECK(parse_error("x 1;") == "f.cal:1:3: '=' or ':' expected");
    CHECK(parse_error("3x = 1;") == "f.cal:1:1: illegal variable name");
    CHECK(parse_error("$1 = 2;") ==
          "f.cal:1:1: illegal variable name (output channels $n = ... are rcalc's)");
    CHECK(parse_error("f(a,2) = 1;") == "f.cal:1:5: illegal parameter name");
    CHECK(parse_error("x = 1 {open") == "f.cal:1:7: '}' expected (comment not closed)");
    CHECK(parse_error("x = a < b;") ==
          "f.cal:1:7: unexpected character '<' (no comparison or logical operators: use if(), "
          "and(), or(), not())");
    CHECK(parse_error("x = f();") == "f.cal:1:7: unexpected character ')'");
    CHECK(parse_error("x = ;") == "f.cal:1:5: unexpected character ';'");
    CHECK(parse_error(std::string(300, '(') + "1" + std::string(300, ')')) ==
          "f.cal:1:1: illegal variable name");
    CHECK(parse_error("x = " + std::string(300, '(') + "1" + std::string(300, ')') + ";")
              .find("expression nested too deeply") != std::string::npos);
    CHECK(parse_error("; ;x=1;;") == "(no error)");
    CHECK(parse_error("x = 1") == "(no error)"); // the last ';' may be left out
}

TEST_CASE("definitions and constants and functions with recursion and arguments", "[cal]") {
    const char* defs = "a = 2; b : a*3; f(x,y) = x*10 + y; g(x) = if(x, x*g(x-1), 1);"
                       "later = 1; later = 5;";
    CHECK(value(defs, "b") == 6);
    CHECK(value(defs, "f(1,2)") == 12);
    CHECK(value(defs, "g(5)") == 120); // recursion
    CHECK(value(defs, "later") == 5);  // the last definition wins
    // A file's definition hides the global one and the built-in of the name.
    CHECK(value("PI = 3; sin(x) = 7;", "PI + sin(0)") == 10);
    // The global definitions stay reachable with a trailing context mark.
    CHECK(value("PI = 3;", "PI`") == Approx(M_PI));
    // Functions passed by name (rayinit.cal's dot and cross), built-ins too.
    CHECK(value("u(i) = select(i,1,2,3); w(i) = select(i,4,5,6);", "dot(u,w)") == 32);
    CHECK(value("u(i) = select(i,1,0,0); w(i) = select(i,0,1,0);", "cross(3,u,w)") == 1);
    CHECK(value("ap(f,x) = f(x); twice(f,x) = ap(f,ap(f,x));", "twice(sqrt, 16)") == 2);
}

TEST_CASE("arguments are evaluated only when used and once per call", "[cal]") {
    // The untaken branch would divide by zero; no warning comes from it.
    Program p = compile("h(x) = if(x, 1, 1/(x-x));", "h(Dx)");
    Context c;
    c.chan[kDx] = 1;
    CHECK(p.eval(c, 0) == 1);
    CHECK(c.warning_count == 0);
    c.chan[kDx] = -1;
    c.new_evaluation();
    CHECK(p.eval(c, 0) == 0);
    REQUIRE(c.warning_count == 1);
    CHECK(c.warnings[0] == "Division by zero");
}

TEST_CASE("a division by zero does not evaluate its numerator, as stock", "[cal]") {
    // The numerator's own domain error would be a second warning; stock skips it where the
    // denominator is 0, and so must the compiled code.
    Program p = compile("d = Dx - 1;", "sqrt(Dx - 2) / d");
    Context c;
    c.chan[kDx] = 1;
    CHECK(p.eval(c, 0) == 0);
    REQUIRE(c.warning_count == 1);
    CHECK(c.warnings[0] == "Division by zero");
    c.chan[kDx] = 6;
    c.new_evaluation();
    CHECK(p.eval(c, 0) == Approx(2.0 / 5.0));
    CHECK(c.warning_count == 1); // (the count runs on)
}

TEST_CASE("built-ins agree with libm", "[cal]") {
    const double xs[] = {-2.5, -0.7, -0.1, 0, 0.3, 0.99, 1.7, 12.25};
    for (double x : xs) {
        std::string a = "(" + std::to_string(x) + ")";
        INFO(a);
        double v = std::stod(std::to_string(x));
        CHECK(value("sin" + a) == std::sin(v));
        CHECK(value("cos" + a) == std::cos(v));
        CHECK(value("tan" + a) == std::tan(v));
        CHECK(value("atan" + a) == std::atan(v));
        CHECK(value("atan2(" + a + ", 0.7)") == std::atan2(v, 0.7));
        CHECK(value("exp" + a) == std::exp(v));
        CHECK(value("floor" + a) == std::floor(v));
        CHECK(value("ceil" + a) == std::ceil(v));
        CHECK(value("erf" + a) == std::erf(v));
        CHECK(value("erfc" + a) == std::erfc(v));
        CHECK(value("abs" + a) == std::fabs(v));
        if (std::fabs(v) <= 1) {
            CHECK(value("asin" + a) == std::asin(v));
            CHECK(value("acos" + a) == std::acos(v));
        }
        if (v > 0) {
            CHECK(value("sqrt" + a) == std::sqrt(v));
            CHECK(value("log" + a) == std::log(v));
            CHECK(value("log10" + a) == std::log10(v));
        }
    }
    CHECK(value("max(3, 9, -1, 4)") == 9);
    CHECK(value("min(3, 9, -1, 4)") == -1);
    CHECK(value("select(2, 10, 20, 30)") == 20);
    CHECK(value("select(0, 10, 20, 30)") == 3); // asks how many
    CHECK(value("if(0, 1, 2)") == 2);           // true only when positive
    CHECK(value("hermite(0, 1, 0, 0, .5)") == 0.5);
}

TEST_CASE("domain errors warn as stock does and give 0 and never NaN", "[cal]") {
    struct Case {
        const char* expr;
        const char* warning;
    } cases[] = {
        {"log(Dx-2)", "log(): domain error"},   {"sqrt(Dx-2)", "sqrt(): domain error"},
        {"acos(Dx+1)", "acos(): domain error"}, {"log(Dx-1)", "log(): range error"},
        {"exp(Dx*1000)", "exp(): range error"}, {"1/(Dx-1)", "Division by zero"},
        {"(Dx-2)^.5", "Illegal power"},         {"select(Dx+5, 1, 2)", "select(): domain error"},
        {"select(Dx+1.6, 1, 2)", "select(): domain error"}, // rounds to 3: one past the last
    };
    for (const Case& k : cases) {
        INFO(k.expr);
        Program p = compile("", k.expr);
        Context c;
        c.chan[kDx] = 1;
        CHECK(p.eval(c, 0) == 0);
        REQUIRE(c.warning_count == 1);
        CHECK(c.warnings[0] == k.warning);
    }
}

TEST_CASE("constant folding", "[cal]") {
    CHECK(compile("", "2*PI*3").is_constant(0));
    CHECK(compile("", "DEGREE*180").is_constant(0));
    CHECK(compile("c : sqrt(16)+hermite(0,1,0,0,.25);", "c").is_constant(0));
    CHECK(compile("f(x) = x*x+1;", "f(3)").is_constant(0));               // pure function, numbers
    CHECK(compile("", "turbulence(1.1, 2.2, 3.3, .125)").is_constant(0)); // recursion folds too
    CHECK(compile("", "arg(2)*2", {{5, 7}, {}}).is_constant(0));          // real args are known
    CHECK(value("", "arg(2)*2", {{5, 7}, {}}) == 14);
    CHECK(value("", "arg(0)", {{5, 7, 9}, {}}) == 3);
    CHECK(!compile("", "Px*2").is_constant(0));
    CHECK(!compile("", "noise3(Px, 1, 2)").is_constant(0));
    // A constant condition keeps only its branch.
    Program p = compile("", "if(PI, Dx, Dy)");
    Context c;
    c.chan[kDx] = 4;
    CHECK(p.eval(c, 0) == 4);
    // The folded value is the evaluated value.
    CHECK(value("", "turbulence(1.1, 2.2, 3.3, .125)") ==
          value("t(s) = turbulence(Dx+1.1, 2.2, 3.3, s);", "t(.125)"));
    // Constant domain errors are errors in the file, as in stock.
    CHECK(error_of("c : log(-1);", "c") == "test.cal:1:5: bad constant expression");
    CHECK(error_of("", "Px/(2-2)") == "expr:1:3: divide by zero constant");
    CHECK(error_of("", "sqrt(-1)") == "expr:1:1: bad constant expression");
}

TEST_CASE("arithmetic on a channel and a number keeps its value and its warnings", "[cal]") {
    Program p = compile("", "Px/40 + 3*Py - (Pz - 2) + Dx*.5 + (.25 + Dy) - 1/Dz");
    Context c;
    c.chan[kPx] = 7.3, c.chan[kPy] = -1.1, c.chan[kPz] = 0.6;
    c.chan[kDx] = 0.2, c.chan[kDy] = -0.4, c.chan[kDz] = 0.8;
    CHECK(p.eval(c, 0) == 7.3 / 40 + 3 * -1.1 - (0.6 - 2) + 0.2 * .5 + (.25 + -0.4) - 1 / 0.8);
    c.new_evaluation();
    c.chan[kDz] = 0; // 1/Dz: the division by a channel still checks
    CHECK(p.eval(c, 0) == 7.3 / 40 + 3 * -1.1 - (0.6 - 2) + 0.2 * .5 + (.25 + -0.4) - 0);
    CHECK(c.warning_count == 1);
    CHECK(error_of("", "Px/0") == "expr:1:3: divide by zero constant");
    // A number with any other operand, on either side.
    Program q = compile("", "(2 - sin(Px)) + (sin(Px) - 2)*3 + 5/(sin(Px)+5) + sin(Px)/4 + 1/sin(Px)");
    Context d;
    d.chan[kPx] = 0.7;
    const double v = std::sin(0.7);
    CHECK(q.eval(d, 0) == (2 - v) + (v - 2) * 3 + 5 / (v + 5) + v / 4 + 1 / v);
    d.new_evaluation();
    d.chan[kPx] = 0;
    CHECK(q.eval(d, 0) == (2 - 0.0) + (0.0 - 2) * 3 + 5 / (0.0 + 5) + 0.0 / 4 + 0);
    CHECK(d.warning_count == 1); // 1/sin(0)
    // Infinities from unchecked products still never give a NaN.
    Program inf = compile("", "Px*1e308*10 - Px*1e308*10");
    Context e;
    e.chan[kPx] = 1;
    CHECK(inf.eval(e, 0) == 0);
    REQUIRE(e.warnings.size() == 1);
    CHECK(e.warnings[0] == "expression: result is not a number");
    // Right-nested sums hold a value on the stack per level: deeper than the code's stack,
    // the entry stays a tree; both give the sum.
    for (int n : {40, 150}) {
        std::string x = "Px";
        for (int i = 0; i < n; ++i)
            x = "Py+(" + x + ")";
        Context f;
        f.chan[kPx] = 0.5, f.chan[kPy] = 0.25;
        CHECK(compile("", x).eval(f, 0) == 0.5 + n * 0.25);
    }
}

TEST_CASE("a program says which ray channels it reads", "[cal]") {
    // Through definitions (rayinit.cal's dot() reads D and N) and $n as well as by name.
    CHECK(compile("", "fnoise3(Px/40, Py/40, Pz/40)").channel_mask() ==
          (1u << kPx | 1u << kPy | 1u << kPz));
    CHECK(compile("f(x) = x*Dz;", "f($10) + Rdot").channel_mask() ==
          (1u << kDz | 1u << kT | 1u << kRdot));
    CHECK(compile("", "dot(D, N)").channel_mask() ==
          (1u << kDx | 1u << kDy | 1u << kDz | 1u << kNx | 1u << kNy | 1u << kNz));
    CHECK(compile("", "2*PI").channel_mask() == 0);
    CHECK(compile("", "source_theta(1)").channel_mask() == ~0u); // reads the ray itself
}

TEST_CASE("undefined names are errors at compile time where referenced", "[cal]") {
    CHECK(error_of("", "E") == "expr:1:1: undefined variable \"E\"");
    CHECK(error_of("x = 1 + nothere;", "x") == "test.cal:1:9: undefined variable \"nothere\"");
    CHECK(error_of("", "nofun(1)") == "expr:1:1: undefined function \"nofun\"");
    CHECK(error_of("", "sin(1, 2)") == "expr:1:1: sin(): too many arguments");
    CHECK(error_of("", "atan2(1)") == "expr:1:1: atan2(): too few arguments");
    CHECK(error_of("", "$99") == "expr:1:1: illegal channel number $99");
    // Unreached definitions may name anything (rayinit.cal's NxP for *func materials).
    CHECK(value("unused = nothere; x = 2;", "x") == 2);
    // Run-time only: too few arguments to a user function, an argument that is not one.
    CHECK(error_of("f(a,b) = a+b;", "f(Px)") == "expr:1:1: f(): too few arguments");
    CHECK(error_of("ap(f,x) = f(x);", "ap(Px, 1)") ==
          "test.cal:1:11: ap(): argument not a function");
    CHECK(error_of("f(a) = a;", "f + Px") ==
          "expr:1:1: a function is used as a variable (call it with arguments)");
    CHECK(error_of("", "arg(3)+Px") == "expr:1:1: missing real argument 3");
}

TEST_CASE("recursion has a depth limit with a clear error", "[cal]") {
    CHECK(error_of("f(x) = f(x+1) + Px;", "f(Px)") ==
          "test.cal:1:8: f(): recursion deeper than 1000 calls (infinite recursion?)");
    CHECK(error_of("a = a + Px;", "a") ==
          "test.cal:1:1: a: recursion deeper than 1000 calls (infinite recursion?)");
    // Deep expressions inside deep recursion meet the nesting limit, not the end of the stack.
    std::string deep = "f(x) = if(x, ";
    for (int i = 0; i < 150; ++i)
        deep += "1*(";
    deep += "f(x-1)" + std::string(150, ')') + " + Px, 0);";
    CHECK(error_of(deep, "f(Px+900)").find("evaluation nested deeper than 20000 levels") !=
          std::string::npos);
    // Deep but finite recursion within the limit works.
    CHECK(value("s(n) = if(n, n + s(n-1), 0);", "s(Dx+900)") == 900 * 901 / 2);
}

TEST_CASE("variables are computed once per evaluation", "[cal]") {
    Program p = compile("v = Dx*2; w = v + v;", "w");
    Context c;
    c.chan[kDx] = 1;
    CHECK(p.eval(c, 0) == 4);
    c.chan[kDx] = 3;
    CHECK(p.eval(c, 0) == 4); // same evaluation: cached
    c.new_evaluation();
    CHECK(p.eval(c, 0) == 12);
}

TEST_CASE("one program evaluates on many threads at once with the same results", "[cal]") {
    Program p = compile("v = turbulence(Px, Py, Pz, .0625) + fnoise3(Px, Py, Pz);"
                        "g(i) = if(i, noise3(Px*i, Py, Pz) + g(i-1), 0);",
                        "v * g(8) + U");
    const int n = 2000;
    auto run = [&](std::vector<double>& out) {
        Context c;
        for (int i = 0; i < n; ++i) {
            c.chan[kPx] = i * 0.013;
            c.chan[kPy] = i * -0.071;
            c.chan[kPz] = 0.5 + i * 0.002;
            c.chan[kNz] = 1;
            c.new_evaluation();
            out[i] = p.eval(c, 0);
        }
    };
    std::vector<double> serial(n);
    run(serial);
    std::vector<std::vector<double>> results(4, std::vector<double>(n));
    std::vector<std::thread> threads;
    for (auto& r : results)
        threads.emplace_back(run, std::ref(r));
    for (auto& t : threads)
        t.join();
    for (const auto& r : results)
        CHECK(r == serial);
}

TEST_CASE("photometric helpers source_theta and source_phi and source_corr", "[cal]") {
    CompileOptions opt;
    opt.real_args = {2, 0.5, 0.25, 0.1}; // multiplier, then box sizes (x y z)
    Program p = Program::compile(
        nullptr, {},
        {parse_expression("source_theta(0)", "e"), parse_expression("source_phi(360)", "e"),
         parse_expression("source_phi(180)", "e"), parse_expression("source_phi(90)", "e"),
         parse_expression("source_corr(3, 0)", "e"), parse_expression("source_corr(3, 1)", "e"),
         parse_expression("source_corr(3, 2)", "e")},
        opt);
    Context c;
    double d[3] = {0.48, -0.6, 0.64}; // unit
    c.chan[kDx] = d[0], c.chan[kDy] = d[1], c.chan[kDz] = d[2], c.chan[kRdot] = 0.8;
    double phi = std::atan2(-d[1], -d[0]) * 180 / M_PI;
    if (phi < 0) phi += 360;
    CHECK(p.eval(c, 0) == Approx(std::acos(0.64) * 180 / M_PI));
    CHECK(p.eval(c, 1) == Approx(phi));
    CHECK(p.eval(c, 2) == Approx(phi < 180 ? phi : 360 - phi));
    double quad = phi >= 180 ? phi - 180 : phi;
    CHECK(p.eval(c, 3) == Approx(quad < 90 ? quad : 180 - quad));
    CHECK(p.eval(c, 4) == 6);               // times arg(1)
    CHECK(p.eval(c, 5) == Approx(6 / 0.8)); // flat emitter: over the cosine
    double area = 0.48 * 0.25 * 0.1 + 0.6 * 0.5 * 0.1 + 0.64 * 0.5 * 0.25;
    CHECK(p.eval(c, 6) == Approx(6 / area)); // box: over the projected area
    CHECK(!p.is_constant(0));
}
