// cal_builtins.h: the built-in functions of Radiance's function language (calfunc.c's library,
// and those rt/func.c and noise3.c add for the renderer).
#pragma once
#include <string>

namespace rt::cal {

enum class Builtin {
    Acos,
    Asin,
    Atan,
    Atan2,
    Ceil,
    Cos,
    Exp,
    Floor,
    If,
    Log,
    Log10,
    Max,
    Min,
    Rand,
    Select,
    Sin,
    Sqrt,
    Tan,
    Arg,
    Erf,
    Erfc,
    SourceCorr,
    SourceTheta,
    SourcePhi,
    Noise3,
    Noise3x,
    Noise3y,
    Noise3z,
    Fnoise3,
    Count
};

struct BuiltinInfo {
    const char* name;
    int min_args;  // fewer is an error where the call is
    bool variadic; // takes more than min_args (max, min, select)
    bool lazy;     // evaluates only the arguments it needs (if, select)
    bool per_ray;  // reads the ray or the primitive (never folded)
};

const BuiltinInfo& builtin_info(Builtin b);
// The built-in of that name, or Builtin::Count.
Builtin find_builtin(const std::string& name);

} // namespace rt::cal
