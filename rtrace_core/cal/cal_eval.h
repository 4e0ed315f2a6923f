// cal_eval.h: the evaluator of compiled programs (internal to rtrace_core/cal).
#pragma once
#include "rtrace_core/cal/cal_builtins.h"
#include "rtrace_core/cal/cal_program.h"

namespace rt::cal {

// Thrown while folding when a subtree turns out not to be constant (it reads a channel, or
// needs more work than folding may spend), or gave a warning (bad = true).
struct FoldAbort {
    bool bad;
};

class Evaluator {
  public:
    Evaluator(const Program& p, Context& c);
    // An entry's value (or a subtree's, while folding): the nesting bound starts here.
    double entry(std::uint32_t i);
    // An entry's code (Program::Code from `start`), the entry being node `entry`.
    double run(std::uint32_t start, std::uint32_t entry);
    double node(std::uint32_t i);

  private:
    friend struct EvalHost;
    // A user function's call: its call site's arguments, evaluated on first use (as stock
    // does), in the caller's activation.
    struct Activation {
        const Program::Function* fn;
        const std::uint32_t* args;
        int nargs;
        std::uint32_t at; // the call's place
        Activation* caller;
        std::uint32_t have = 0; // bit i: val[i] is computed
        double val[16];
    };
    const Program& p_;
    Context& c_;
    Activation* act_ = nullptr;
    // What node() reads at every step, held here rather than reached through p_ and c_.
    const Program::Node* nodes_;
    const std::uint32_t* kids_;
    const double* chan_;
    bool folding_;

    // A kid's value: numbers and channels and their fused arithmetic (most operands) without
    // a call.
    double val(std::uint32_t k) {
        const Program::Node& n = nodes_[k];
        if (!folding_) switch (n.op) {
            case Program::Num:
                return n.num;
            case Program::Chan:
                return chan_[n.a];
            case Program::ChanAddNum:
                return chan_[n.a] + n.num;
            case Program::ChanSubNum:
                return chan_[n.a] - n.num;
            case Program::ChanMulNum:
                return chan_[n.a] * n.num;
            case Program::ChanDivNum:
                return chan_[n.a] / n.num;
            default:
                break;
            }
        return node(k);
    }
    double param(int i);
    double call_user(int fn, const std::uint32_t* args, int nargs, std::uint32_t at);
    double call_param(const Program::Node& n);
    double builtin(int b, const std::uint32_t* args, int nargs, std::uint32_t at);
    double math(Builtin b, const double* x);
    double variable(int v);
    double source_function(Builtin b, const std::uint32_t* args, std::uint32_t at);
    double checked(double r, const char* name);
    void warn(const std::string& what);
    // A call or variable (name and suffix name it in errors) whose body is `depth` deep.
    void enter(const SrcLoc& at, const std::string& name, const char* suffix,
               std::uint32_t depth);
    void leave(std::uint32_t depth) {
        --c_.depth_;
        c_.nodes_deep_ -= depth;
    }
    void nest(std::uint32_t at, std::uint32_t depth) {
        c_.nodes_deep_ += depth;
        if (c_.nodes_deep_ > kMaxNodeDepth) too_deep(at);
    }
    [[noreturn]] void too_deep(std::uint32_t at);
    [[noreturn]] void fail(std::uint32_t at, const std::string& what) const;
};

// Code without variables or subtrees (Program::code_pure_), run on the Context alone.
double run_pure_code(const Program& p, Context& ctx, std::uint32_t start);
// A pure entry of Program::Shape's form, its value as run_pure_code gives it.
double run_shape(const Program& p, Context& ctx, const Program::Shape& s);
// Sets s.run and s.math for a shape (left null where no code is made for its forms).
void shape_runner(Program::Shape& s);

// An entry's value as the host gets it: never a NaN (sums and products of infinities can still
// make one).
inline double entry_result(double r, Context& ctx) {
    if (r == r) return r;
    ctx.warn("expression: result is not a number");
    return 0;
}

} // namespace rt::cal
