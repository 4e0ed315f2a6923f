// args_test.cpp: the argument toolkit: values, reals, integers in a range, switches, and option
// tables that parse and print -defaults; errors say what was wrong without a tool's name.
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/options.h"

#include <catch2/catch.hpp>

namespace {

// The message of the rt::Error that f throws (exit code 1), or "" if it throws none.
template <class F> std::string user_error_of(F f) {
    try {
        f();
    } catch (const rt::Error& e) {
        CHECK(e.exit_code() == 1);
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("args: reals, integers and missing values", "[args]") {
    const rt::Args a = {"-x", "12", "-y", "1.5", "-z", "inf", "-n"};
    CHECK(rt::int_arg(a, 0) == 12);
    CHECK(rt::real_arg(a, 2) == 1.5);
    CHECK(rt::real_arg(a, 0) == 12);
    CHECK(user_error_of([&] { rt::int_arg(a, 2); }) == "bad integer \"1.5\" for option -y");
    CHECK(user_error_of([&] { rt::real_arg(a, 4); }) == "bad number \"inf\" for option -z");
    CHECK(user_error_of([&] { rt::real_arg(a, 6); }) == "missing value for option -n");
    CHECK(user_error_of([&] { rt::int_arg(a, 0, 1, 1, 10); }) == "bad integer \"12\" for option -x");
    CHECK(rt::parse_int("1024", 1, 1024) == 1024);
    CHECK(!rt::parse_int("1025", 1, 1024));
    CHECK(!rt::parse_int("", 0, 10));
    CHECK(!rt::parse_real("1x"));
    CHECK(!rt::parse_real("nan"));
    CHECK(rt::parse_real("-2e3") == -2000.0);
    CHECK(rt::join_args({"nconv", "-M", "ea", "in.hdr"}) == "nconv -M ea in.hdr");
    CHECK(rt::join_args({"nconv", "-M", "ea"}, 1) == "-M ea");
}

TEST_CASE("args: Radiance's switches", "[args]") {
    bool v = true;
    CHECK(rt::parse_bool_option("-bv", "-bv", v));
    CHECK(!v);
    CHECK(rt::parse_bool_option("-bv+", "-bv", v));
    CHECK(v);
    CHECK(rt::parse_bool_option("-bv0", "-bv", v));
    CHECK(!v);
    CHECK(rt::parse_bool_option("-bv1", "-bv", v));
    CHECK(v);
    CHECK(!rt::parse_bool_option("-bvx", "-bv", v));
    CHECK(!rt::parse_bool_option("-b", "-bv", v));
}

TEST_CASE("args: a table parses its options and prints their -defaults", "[args]") {
    struct Opt {
        double a = 0.5;
        int n = 3;
        bool on = true;
        rt::Color c{0, 0, 0};
        double m = 0;
    } o;
    const rt::OptionTable t = {
        {"-a", &o.a, "-a %f\t# a real\n"},
        {"-n", &o.n, "-n %d\t# an integer\n"},
        {"-s", &o.on, "-s%c\t# switch %s\n", "on", "off"},
        {"-c", &o.c, "-c %g %g %g\t# a colour\n"},
        {"-m", &o.m, "-m %g\t# media\n", "", "", "participating media"},
    };
    CHECK(rt::table_defaults(t) == "-a 0.500000\t# a real\n-n 3\t# an integer\n-s+\t# switch on\n"
                                   "-c 0 0 0\t# a colour\n-m 0\t# media\n");
    const rt::Args a = {"-a", "2", "-n", "7", "-s-", "-c", "1", "2", "3", "-m", "0", "-q", "-m", "1"};
    CHECK(rt::parse_table_option(t, a, 0) == 1);
    CHECK(rt::parse_table_option(t, a, 2) == 1);
    CHECK(rt::parse_table_option(t, a, 4) == 0);
    CHECK(rt::parse_table_option(t, a, 5) == 3);
    CHECK(rt::parse_table_option(t, a, 9) == 1);
    CHECK(rt::parse_table_option(t, a, 11) == -1);
    CHECK(o.a == 2);
    CHECK(o.n == 7);
    CHECK(!o.on);
    CHECK(o.c.g == 2);
    CHECK(user_error_of([&] { rt::parse_table_option(t, a, 12); }) ==
          "option -m (participating media) is not supported yet");
    CHECK(rt::table_defaults(t) == "-a 2.000000\t# a real\n-n 7\t# an integer\n-s-\t# switch off\n"
                                   "-c 1 2 3\t# a colour\n-m 0\t# media\n");
}

TEST_CASE("args: a table's ranges and the nouns of its errors", "[args]") {
    double c = 1;
    int leaf = 4, k = 2;
    const rt::OptionTable t = {
        {"-c", &c, "-c %g\n", "", "", nullptr, 0, HUGE_VAL, "contrast"},
        {"-l", &leaf, "-l %d\n", "", "", nullptr, 1, 4096, "leaf size"},
        {"-k", &k, "-k %d\n", "", "", nullptr, 0, 9},
    };
    const rt::Args a = {"-c", "0.5", "-c", "-1", "-l", "4096", "-l", "0", "-l", "x", "-k", "10"};
    CHECK(rt::parse_table_option(t, a, 0) == 1);
    CHECK(c == 0.5);
    CHECK(user_error_of([&] { rt::parse_table_option(t, a, 2); }) == "bad contrast \"-1\" for option -c");
    CHECK(c == 0.5); // a refused value is not stored
    CHECK(rt::parse_table_option(t, a, 4) == 1);
    CHECK(leaf == 4096);
    CHECK(user_error_of([&] { rt::parse_table_option(t, a, 6); }) == "bad leaf size \"0\" for option -l");
    CHECK(user_error_of([&] { rt::parse_table_option(t, a, 8); }) == "bad leaf size \"x\" for option -l");
    CHECK(user_error_of([&] { rt::parse_table_option(t, a, 10); }) == "bad integer \"10\" for option -k");
    CHECK(rt::table_defaults(t) == "-c 0.5\n-l 4096\n-k 2\n");
}

TEST_CASE("args: a table's usage text names each option and its value words", "[args]") {
    double g = 0;
    int n = 0;
    bool f = false;
    rt::Color e{1, 1, 1};
    const rt::OptionTable t = {
        {"-G", &g, "", "", "", nullptr, 0, HUGE_VAL, nullptr, "sigma"},
        {"-n", &n, ""},
        {"-F", &f, ""},
        {"-E", &e, "", "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "dz dn da"},
        {"-c", &e, ""},
    };
    CHECK(rt::table_usage(t) == "[-G sigma][-n n][-F][-E dz dn da][-c r g b]");
}

TEST_CASE("args: rpict's options through their tables", "[args][options]") {
    rt::RenderOptions r;
    rt::PictureOptions p;
    const rt::Args a = {"-ab", "2", "-dv-", "-av", ".1", ".2", ".3", "-ps", "0", "-x", "0",
                        "-pm", "1", "-vp", "1", "x", "3", "-ae", "m", "-ai", "n"};
    CHECK(rt::parse_render_option(r, a, 0) == 1);
    CHECK(rt::parse_render_option(r, a, 2) == 0);
    CHECK(rt::parse_render_option(r, a, 3) == 3);
    CHECK(rt::parse_picture_option(p, a, 7) == 1);
    CHECK(r.ab == 2);
    CHECK(!r.dv);
    CHECK(r.av.b == 0.3);
    CHECK(p.ps == 1); // rpict takes -ps 0 as 1
    CHECK(user_error_of([&] { rt::parse_picture_option(p, a, 9); }) == "bad x resolution");
    CHECK(user_error_of([&] { rt::parse_picture_option(p, a, 11); }) ==
          "option -pm (motion blur) is not supported yet");
    CHECK(user_error_of([&] { rt::parse_picture_option(p, a, 13); }) == "bad number \"x\"");
    CHECK(rt::parse_render_option(r, a, 17) == 1);
    CHECK(user_error_of([&] { rt::parse_render_option(r, a, 19); }) ==
          "cannot use both -ae/-aE and -ai/-aI");
    const std::string d = rt::defaults_text(r, p);
    CHECK(d.find("-ab 2        \t\t\t# ambient bounces\n") != std::string::npos);
    CHECK(d.find("-dv-\t\t\t\t# direct visibility off\n") != std::string::npos);
    CHECK(d.find("-ps 1        \t\t\t# pixel sample\n") != std::string::npos);
}
