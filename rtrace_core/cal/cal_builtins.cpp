// cal_builtins.cpp: the table of built-in functions.
#include "rtrace_core/cal/cal_builtins.h"

namespace rt::cal {

namespace {
// In enum order.
const BuiltinInfo kInfo[] = {
    {"acos", 1, false, false, false},        {"asin", 1, false, false, false},
    {"atan", 1, false, false, false},        {"atan2", 2, false, false, false},
    {"ceil", 1, false, false, false},        {"cos", 1, false, false, false},
    {"exp", 1, false, false, false},         {"floor", 1, false, false, false},
    {"if", 3, false, true, false},           {"log", 1, false, false, false},
    {"log10", 1, false, false, false},       {"max", 1, true, false, false},
    {"min", 1, true, false, false},          {"rand", 1, false, false, false},
    {"select", 1, true, true, false},        {"sin", 1, false, false, false},
    {"sqrt", 1, false, false, false},        {"tan", 1, false, false, false},
    {"arg", 1, false, false, false},         {"erf", 1, false, false, false},
    {"erfc", 1, false, false, false},        {"source_corr", 2, false, false, true},
    {"source_theta", 1, false, false, true}, {"source_phi", 1, false, false, true},
    {"noise3", 3, false, false, false},      {"noise3x", 3, false, false, false},
    {"noise3y", 3, false, false, false},     {"noise3z", 3, false, false, false},
    {"fnoise3", 3, false, false, false},
};
static_assert(sizeof(kInfo) / sizeof(kInfo[0]) == static_cast<int>(Builtin::Count));
} // namespace

const BuiltinInfo& builtin_info(Builtin b) {
    return kInfo[static_cast<int>(b)];
}

Builtin find_builtin(const std::string& name) {
    for (int i = 0; i < static_cast<int>(Builtin::Count); ++i)
        if (name == kInfo[i].name) return static_cast<Builtin>(i);
    return Builtin::Count;
}

} // namespace rt::cal
