// cal_fuzz.cpp: libFuzzer target for the function language: parses the input as a .cal file,
// compiles its first definition's name (or the text as an expression) and evaluates it.
#include "rtrace_core/cal/cal_program.h"
#include "rtrace_core/error.h"

#include <cmath>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    using namespace rt::cal;
    CompileOptions opt;
    opt.real_args = {1, 2, 3};
    for (int as_file = 0; as_file < 2; ++as_file) {
        try {
            Unit u;
            Ast entry;
            if (as_file) {
                u = parse_unit(text, "fuzz.cal");
                if (u.defs.empty() || u.defs.back().is_function) continue;
                entry = parse_expression(u.defs.back().name, "entry");
            } else {
                entry = parse_expression(text, "fuzz");
            }
            Program p = Program::compile(nullptr, {&u}, {entry}, opt);
            Context c;
            for (int i = 1; i <= kStandardChannels; ++i)
                c.chan[i] = 0.25 * i - 3;
            double v = p.eval(c, 0);
            if (std::isnan(v)) __builtin_trap(); // a NaN must never come out
        } catch (const rt::Error&) {
        }
    }
    return 0;
}
