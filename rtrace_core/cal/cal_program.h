// cal_program.h: a compiled function-language program (names resolved, constants folded) and
// the per-thread context its evaluation reads and caches in.
#pragma once
#include "rtrace_core/cal/cal_parse.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rt::cal {

// The ray channels in stock's numbering ($1..$27); Program channel n reads Context::chan[n].
enum Channel : int {
    kDx = 1,
    kDy,
    kDz,
    kNx,
    kNy,
    kNz,
    kPx,
    kPy,
    kPz,
    kT,
    kRdot,
    kS,
    kTx,
    kTy,
    kTz,
    kIx,
    kIy,
    kIz,
    kJx,
    kJy,
    kJz,
    kKx,
    kKy,
    kKz,
    kTs,
    kLu,
    kLv,
    kStandardChannels = kLv
};
// "Dx" for kDx etc.; null outside 1..kStandardChannels.
const char* channel_name(int channel);

struct CompileOptions {
    std::vector<double> real_args;           // arg(1)..arg(n); arg(0) is n
    std::vector<std::string> extra_channels; // host-set variables, channels kStandardChannels+1..
};

class Program;

// Per-thread (or per-call) evaluation state: the channel values the host fills, the cache of
// variable values for the current evaluation, and the warnings (domain errors) seen. A Context
// is never shared between threads; a Program is, read-only.
class Context {
  public:
    std::vector<double> chan = std::vector<double>(kStandardChannels + 1, 0.0);
    // Starts a new evaluation (a new ray): cached variable values are forgotten.
    void new_evaluation() { ++tick_; }
    // The host's number for the hit now being evaluated (0: none). Patterns of one chain see
    // the same hit: where the channels were filled for this number without a transform, a
    // second pattern without one finds them filled (Pattern::set_ray).
    std::uint64_t hit = 0;
    // Starts a new evaluation where the channels `mask` reads were filled, untransformed, for
    // this hit; false where they must be filled.
    bool reuse_channels(std::uint32_t mask) {
        if (hit == 0 || filled_hit_ != hit || (mask & ~filled_mask_) != 0) return false;
        ++tick_;
        return true;
    }
    // Warnings in stock's words ("log(): domain error"), the first few kept; the offending
    // operation gave 0, as in stock.
    std::uint64_t warning_count = 0;
    std::vector<std::string> warnings;
    void warn(const std::string& what);

  private:
    double eval_entry(Context& ctx, std::size_t i) const;
    void eval_entries(Context& ctx, std::size_t first, std::size_t n, double* out) const;
    friend class Evaluator;
    friend class Linker;
    friend class Program;
    friend class Pattern;
    const Program* bound_ = nullptr;
    std::uint64_t filled_hit_ = 0;  // the hit whose untransformed channels chan holds (0: none)
    std::uint32_t filled_mask_ = 0; // which of them
    std::uint64_t tick_ = 1, bound_tick_ = 0;
    std::vector<std::uint64_t> var_tick_;
    std::vector<double> var_value_;
    int depth_ = 0;      // calls and variables being evaluated
    long nodes_deep_ = 0; // nested node evaluations at most (the static depths of what is open)
    // Compile-time folding: channel reads abort, and the work is bounded.
    bool folding_ = false;
    long budget_ = 0;
};

// User-defined functions and variables may nest this deep in one evaluation, and evaluation
// of nodes this deep (a few MB of stack at most); deeper is an error.
constexpr int kMaxCallDepth = 1000;
constexpr int kMaxNodeDepth = 20000;

class Program {
  public:
    // Links the entry expressions against the definitions: those of `files` (searched in order),
    // then `global` (rayinit.cal), then the ray channels and the built-in functions. Only what
    // the entries reach is compiled; an undefined name among it, a built-in called with too
    // few arguments or a bad constant expression is an rt::Error (user) at its place.
    static Program compile(const Unit* global, const std::vector<const Unit*>& files,
                           const std::vector<Ast>& entries, const CompileOptions& opt);

    std::size_t entries() const { return entry_.size(); }
    // Value of entry i for the channels in ctx. Thread-safe with one Context per thread.
    double eval(Context& ctx, std::size_t i) const {
        if (i < shape_.size() && shape_[i].run) return shape_[i].run(*this, shape_[i], ctx);
        return eval_entry(ctx, i);
    }
    // Entries first..first+n-1 into out (a colour's three, a texture's three), as eval each.
    void eval(Context& ctx, std::size_t first, std::size_t n, double* out) const {
        std::size_t i = first;
        if (ctx.chan.size() < channels_) ctx.chan.resize(channels_, 0.0);
        double x[3];
        for (; i < first + n && i < shape_.size() && shape_[i].run; ++i) {
            const Shape& s = shape_[i];
            if (!s.finish) {
                out[i - first] = s.run(*this, s, ctx);
                continue;
            }
            if (i == first || !s.same_args) s.args(s, ctx.chan.data(), x);
            out[i - first] = s.finish(s, ctx, x);
        }
        if (i < first + n) eval_entries(ctx, i, first + n - i, out + (i - first));
    }
    // True when entry i folded to a constant (it reads no channel).
    bool is_constant(std::size_t i) const;
    std::size_t channels() const { return channels_; } // size ctx.chan must have
    // Bit n set: the program may read ray channel n (1..kStandardChannels), so a host fills
    // only those.
    std::uint32_t channel_mask() const { return channel_mask_; }
    // How many nodes the compiled entries and definitions hold (for tests of folding).
    std::size_t node_count() const { return node_.size(); }
    std::size_t function_count() const { return fn_.size(); }
    std::size_t variable_count() const { return var_.size(); }

    // Compiled form: a tree in arrays, references resolved to indices.
    enum Op : std::uint8_t {
        Num,
        Chan,
        Var,
        Param,
        FuncRef,
        Call,
        CallParam,
        Builtin,
        Neg,
        Add,
        Sub,
        Mul,
        Div,
        Pow,
        // A channel and a number, fused after folding (Chan op Num, or Num op Chan for the
        // commutative two): the commonest operands, read without a call. A number is
        // never 0 in ChanDivNum (a constant zero divisor is an error at compile time).
        ChanAddNum,
        ChanSubNum,
        ChanMulNum,
        ChanDivNum
    };
    struct Node {
        Op op = Num;
        std::uint16_t nkids = 0;
        std::int32_t a = 0;     // channel, variable, parameter, function or built-in index
        std::uint32_t kids = 0; // first kid's index in kid_
        double num = 0;
        std::uint32_t loc = 0;   // index in loc_
        std::uint32_t depth = 1; // nodes on the longest path down from here (bounds the stack)
    };
    // An entry as code for a stack machine: what its tree does, in postfix order, without a
    // call per node. Subtrees that call functions, are lazy (if, select) or read the ray
    // through built-ins stay trees (CTree); variables keep their per-evaluation cache (CVar).
    enum CodeOp : std::uint8_t {
        CNum,
        CChan,
        CChanAddNum,
        CChanSubNum,
        CChanMulNum,
        CChanDivNum,
        CNeg,
        CAdd,
        CSub,
        CMul,
        CDiv,
        CPow,
        CAddNum, // the top and a number (num); a divisor is never 0
        CSubNum,
        CNumSub,
        CMulNum,
        CDivNum,
        CMath, // a built-in of its arguments' values alone (a), its arguments on the stack
        CVar,
        CTree,
        CEnd
    };
    struct Code {
        CodeOp op = CEnd;
        std::uint8_t nargs = 0; // CMath: the built-in's arguments
        std::int32_t a = 0;     // channel, variable or built-in
        std::uint32_t node = 0; // the node it comes from (CTree: the subtree)
        double num = 0;
    };
    static constexpr int kCodeStack = 64; // deeper entries stay trees
    // A pure entry of the commonest shape, a*f(x/c, y/c, z/c) + b: a built-in of numbers and
    // channels (each perhaps with a number), then arithmetic with numbers. It runs without the
    // stack machine's dispatch per operation, the same operations in the same order.
    struct Shape {
        std::int8_t nargs = -1; // -1: the entry is not of the shape
        std::uint8_t nposts = 0;
        std::int32_t fn = 0; // the built-in
        Code arg[3];         // CNum, CChan or CChan..Num
        Code post[4];        // CNeg or C..Num
        // The entry's value (not a NaN), by code made for its operand and operation forms
        // (shape_runner); null: by the general code.
        double (*run)(const Program&, const Shape&, Context&) = nullptr;
        // The built-in of its arguments, and what it is told besides (noise3x/y/z: one
        // function, the axis told: calls by turns of one function are foreseen, of three not).
        double (*math)(const double*, int) = nullptr;
        int math_arg = 0;
        // run in two steps where made (null otherwise): the arguments from the channels, then
        // the value from them; same_args: the arguments are the previous entry's, so a colour's
        // or texture's three of one point (noise3x/y/z(Px/20, Py/20, Pz/20)) take them once.
        void (*args)(const Shape&, const double* chan, double* x) = nullptr;
        double (*finish)(const Shape&, Context&, const double* x) = nullptr;
        bool same_args = false;
    };
    static constexpr std::uint32_t kNoCode = ~0u;
    struct Function {
        std::string name;
        int nparams = 0;
        bool constant = false;
        std::uint32_t body = 0;
        SrcLoc loc;
    };
    struct Variable {
        std::string name;
        std::uint32_t body = 0;
        SrcLoc loc;
    };

  private:
    double eval_entry(Context& ctx, std::size_t i) const;
    void eval_entries(Context& ctx, std::size_t first, std::size_t n, double* out) const;
    friend class Evaluator;
    friend class Linker;
    friend double run_pure_code(const Program& p, Context& ctx, std::uint32_t start);
    friend double run_shape(const Program& p, Context& ctx, const Shape& s);
    std::vector<Node> node_;
    std::vector<std::uint32_t> kid_;
    std::vector<SrcLoc> loc_;
    std::vector<Function> fn_;
    std::vector<Variable> var_;
    std::vector<std::uint32_t> entry_;
    std::vector<std::uint32_t> entry_code_; // start in code_, or kNoCode
    std::vector<char> code_pure_;           // entry i's code reads no variable, holds no tree
    std::vector<Shape> shape_;              // entry i's shape (nargs -1 where it has none)
    std::vector<Code> code_;
    std::vector<double> real_args_;
    std::size_t channels_ = kStandardChannels + 1;
    std::uint32_t channel_mask_ = 0;
};

} // namespace rt::cal
