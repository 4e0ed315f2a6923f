// args.h: the typed command-line toolkit every qsr tool parses with (as Radiance's renderopts.c,
// pbrt's util/args.h, OIIO's ArgParse): values after an option, reals, integers in a range,
// Radiance's switches, and option tables that both parse and print -defaults.
#pragma once
#include "rtrace_core/vec.h"

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rt {

using Args = std::vector<std::string>;

// Errors are rt::Error (User) saying what was wrong; rt::tool_main puts the tool's name in front.

// The k-th word after the option args[i]: "missing value for option -x" when there is none.
const std::string& arg_value(const Args& args, size_t i, size_t k = 1);
// A finite real number, or "bad number "s" for option -x".
double real_arg(const Args& args, size_t i, size_t k = 1);
// A decimal integer in [lo, hi], or "bad integer "s" for option -x".
int int_arg(const Args& args, size_t i, size_t k = 1, long lo = -1000000000, long hi = 1000000000);
// Three reals (-av r g b).
Color color_arg(const Args& args, size_t i);

// The number syntax alone, for tools that word their own errors: the whole word must be a finite
// real number / a decimal integer in [lo, hi].
std::optional<double> parse_real(const std::string& s);
std::optional<long> parse_int(const std::string& s, long lo, long hi);

// Radiance's switch syntax: "-bv" toggles, "-bv+"/"-bv1" on, "-bv-"/"-bv0" off. Returns false if
// `arg` is not `name` with such a suffix.
bool parse_bool_option(const std::string& arg, const std::string& name, bool& value);

// The words joined by blanks, as a header's command line.
std::string join_args(const Args& args, size_t first = 0);

// One entry of an option table: the option's name, the variable it sets, and its -defaults line (a
// printf format given the value; a switch's format is given '+' or '-' and then the on or off
// word). A tool builds its table over its options struct (as OIIO's ArgParse binds variables),
// and the same table parses the command line and prints -defaults, so the two cannot drift apart.
struct OptionSpec {
    const char* name;
    std::variant<double*, int*, bool*, Color*> field;
    const char* line;
    const char* on = "";  // switches: the word for + in the line
    const char* off = ""; // ... and for -
    // Set: only 0 (black) is accepted; another value is "option -x (what) is not supported yet".
    const char* unsupported = nullptr;
    // Numbers: the accepted range (integers: within int_arg's default range too) and the noun of
    // the error for a value outside it or not a number ("bad <noun> "s" for option -x"; null:
    // "number" for reals, "integer" for integers).
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    const char* noun = nullptr;
    // The value's words in the usage text ("[-G sigma]"); null: "n", and "r g b" for colours.
    const char* words = nullptr;
};
using OptionTable = std::vector<OptionSpec>;

// Parses args[i] if the table has it: returns the extra words used, or -1 if it is not there.
int parse_table_option(const OptionTable& table, const Args& args, size_t i);
// The -defaults lines of a table's options, in table order.
std::string table_defaults(const OptionTable& table);
// The table's part of a usage text, in table order: "[-G sigma][-L]...".
std::string table_usage(const OptionTable& table);

} // namespace rt
