// cal_eval.cpp: evaluation of compiled programs with stock's semantics: variables computed once
// per evaluation, function arguments evaluated lazily and once per call, domain errors warned
// and replaced by 0.
#include "rtrace_core/cal/cal_eval.h"

#include "rtrace_core/cal/cal_builtins.h"
#include "rtrace_core/cal/cal_noise.h"
#include "rtrace_core/error.h"

#include <cmath>
#include <type_traits>

namespace rt::cal {

void Context::warn(const std::string& what) {
    ++warning_count;
    if (warnings.size() < 8) warnings.push_back(what);
}

Evaluator::Evaluator(const Program& p, Context& c)
    : p_(p), c_(c), nodes_(p.node_.data()), kids_(p.kid_.data()), folding_(c.folding_) {
    // Programs without variables (most patterns) need no cache, nor rebinding when the
    // thread's context moves between patterns.
    if (!p_.var_.empty() && (c_.bound_ != &p_ || c_.var_tick_.size() != p_.var_.size())) {
        c_.bound_ = &p_;
        c_.var_tick_.assign(p_.var_.size(), 0);
        c_.var_value_.assign(p_.var_.size(), 0.0);
    }
    if (c_.chan.size() < p_.channels_) c_.chan.resize(p_.channels_, 0.0);
    chan_ = c_.chan.data();
}

void Evaluator::fail(std::uint32_t at, const std::string& what) const {
    throw Error(ErrorKind::User, p_.loc_[at].str() + ": " + what);
}

void Evaluator::warn(const std::string& what) {
    if (folding_) throw FoldAbort{true};
    c_.warn(what);
}

// Library results that are not numbers (or infinite) are stock's domain and range errors.
double Evaluator::checked(double r, const char* name) {
    if (std::isfinite(r)) return r;
    if (std::isnan(r)) {
        warn(std::string(name) + "(): domain error");
        return 0;
    }
    if (std::isinf(r)) {
        warn(std::string(name) + "(): range error");
        return 0;
    }
    return r;
}

void Evaluator::enter(const SrcLoc& at, const std::string& name, const char* suffix,
                      std::uint32_t depth) {
    if (++c_.depth_ > kMaxCallDepth) {
        c_.depth_ = 0;
        if (folding_) throw FoldAbort{false};
        throw Error(ErrorKind::User, at.str() + ": " + name + suffix + ": recursion deeper than " +
                                         std::to_string(kMaxCallDepth) +
                                         " calls (infinite recursion?)");
    }
    c_.nodes_deep_ += depth;
    if (c_.nodes_deep_ > kMaxNodeDepth) {
        c_.nodes_deep_ = 0;
        if (folding_) throw FoldAbort{false};
        throw Error(ErrorKind::User, at.str() + ": " + name + suffix +
                                         ": evaluation nested deeper than " +
                                         std::to_string(kMaxNodeDepth) +
                                         " levels (infinite recursion?)");
    }
}

// The nesting of node evaluations is bounded too, so that deep expressions inside deep
// recursion stay well within a thread's stack. It is counted where evaluation enters a body
// (an entry, a call, a variable, an argument), by that body's static depth, which bounds the
// nesting inside it: no count per node.
void Evaluator::too_deep(std::uint32_t at) {
    c_.nodes_deep_ = 0;
    if (folding_) throw FoldAbort{false};
    fail(at, "evaluation nested deeper than " + std::to_string(kMaxNodeDepth) +
                 " levels (infinite recursion?)");
}

double Evaluator::entry(std::uint32_t i) {
    c_.depth_ = 0;
    c_.nodes_deep_ = 0;
    nest(nodes_[i].loc, nodes_[i].depth);
    return node(i);
}

double Evaluator::node(std::uint32_t i) {
    const Program::Node& n = nodes_[i];
    if (folding_ && --c_.budget_ < 0) throw FoldAbort{false};
    const std::uint32_t* k = kids_ + n.kids;
    switch (n.op) {
    case Program::Num:
        return n.num;
    case Program::Chan:
        if (folding_) throw FoldAbort{false};
        return chan_[n.a];
    case Program::Var:
        return variable(n.a);
    case Program::Param:
        return param(n.a);
    case Program::FuncRef:
        fail(n.loc, "a function is used as a variable (call it with arguments)");
    case Program::Call:
        return call_user(n.a, k, n.nkids, n.loc);
    case Program::CallParam:
        return call_param(n);
    case Program::Builtin:
        return builtin(n.a, k, n.nkids, n.loc);
    case Program::Neg:
        return -val(k[0]);
    case Program::Add:
        return val(k[0]) + val(k[1]);
    case Program::Sub:
        return val(k[0]) - val(k[1]);
    case Program::Mul:
        return val(k[0]) * val(k[1]);
    case Program::Div: {
        double den = val(k[1]);
        if (den == 0.0) {
            warn("Division by zero");
            return 0;
        }
        return val(k[0]) / den;
    }
    case Program::ChanAddNum:
    case Program::ChanSubNum:
    case Program::ChanMulNum:
    case Program::ChanDivNum:
        if (folding_) throw FoldAbort{false};
        return val(i);
    case Program::Pow: {
        double b = val(k[0]), e = val(k[1]);
        double r = std::pow(b, e);
        if (!std::isfinite(r)) {
            warn("Illegal power");
            return 0;
        }
        return r;
    }
    }
    throw Error(ErrorKind::Internal, p_.loc_[n.loc].str() + ": bad node in a compiled program");
}

double Evaluator::variable(int v) {
    if (c_.var_tick_[v] == c_.tick_) return c_.var_value_[v];
    const Program::Variable& var = p_.var_[v];
    const std::uint32_t depth = nodes_[var.body].depth;
    enter(var.loc, var.name, "", depth);
    Activation* saved = act_;
    act_ = nullptr; // a variable's definition sees no function's parameters
    double r = node(var.body);
    act_ = saved;
    leave(depth);
    c_.var_tick_[v] = c_.tick_;
    c_.var_value_[v] = r;
    return r;
}

double Evaluator::param(int i) {
    Activation* a = act_;
    if (i < 16 && (a->have >> i & 1)) return a->val[i];
    if (i >= a->nargs) fail(a->at, a->fn->name + "(): too few arguments");
    act_ = a->caller;
    const std::uint32_t depth = nodes_[a->args[i]].depth;
    nest(a->at, depth);
    double r = node(a->args[i]);
    c_.nodes_deep_ -= depth;
    act_ = a;
    if (i < 16) {
        a->val[i] = r;
        a->have |= 1u << i;
    }
    return r;
}

double Evaluator::call_user(int fn, const std::uint32_t* args, int nargs, std::uint32_t at) {
    const Program::Function& f = p_.fn_[fn];
    const std::uint32_t depth = nodes_[f.body].depth;
    enter(p_.loc_[at], f.name, "()", depth);
    Activation a;
    a.fn = &f;
    a.args = args;
    a.nargs = nargs;
    a.at = at;
    a.caller = act_;
    act_ = &a;
    double r = node(f.body);
    act_ = a.caller;
    leave(depth);
    return r;
}

// A parameter called as a function: the argument named a function at some caller up the chain.
double Evaluator::call_param(const Program::Node& n) {
    const Activation* a = act_;
    int i = n.a;
    for (;;) {
        if (i >= a->nargs) fail(n.loc, a->fn->name + "(): too few arguments");
        const Program::Node& arg = p_.node_[a->args[i]];
        if (arg.op == Program::FuncRef) {
            const std::uint32_t* k = p_.kid_.data() + n.kids;
            if (arg.a >= 0) return call_user(arg.a, k, n.nkids, n.loc);
            int b = -arg.a - 1;
            if (n.nkids < builtin_info(static_cast<Builtin>(b)).min_args)
                fail(n.loc, std::string(builtin_info(static_cast<Builtin>(b)).name) +
                                "(): too few arguments");
            return builtin(b, k, n.nkids, n.loc);
        }
        if (arg.op != Program::Param || !a->caller)
            fail(n.loc, a->fn->name + "(): argument not a function");
        i = arg.a;
        a = a->caller;
    }
}

double Evaluator::builtin(int b, const std::uint32_t* k, int nargs, std::uint32_t at) {
    auto arg = [&](int i) { return val(k[i]); };
    switch (static_cast<Builtin>(b)) {
    case Builtin::If:
        return arg(0) > 0.0 ? arg(1) : arg(2);
    case Builtin::Select: {
        double a0 = arg(0);
        if (!(a0 >= -.5 && a0 < nargs)) {
            warn("select(): domain error");
            return 0;
        }
        int n = static_cast<int>(a0 + .5);
        if (n >= nargs) {
            warn("select(): domain error");
            return 0;
        }
        return n == 0 ? nargs - 1 : arg(n);
    }
    case Builtin::Max:
    case Builtin::Min: {
        double r = arg(0);
        for (int i = nargs - 1; i > 0; --i) {
            double v = arg(i);
            if (static_cast<Builtin>(b) == Builtin::Max ? r < v : r > v) r = v;
        }
        return r;
    }
    case Builtin::Arg: {
        double x = arg(0);
        if (!(std::fabs(x) < 1e9)) fail(at, "arg(): bad argument number");
        int n = static_cast<int>(x + .5);
        if (n < 1) return static_cast<double>(p_.real_args_.size());
        if (n > static_cast<int>(p_.real_args_.size()))
            fail(at, "missing real argument " + std::to_string(n));
        return p_.real_args_[n - 1];
    }
    case Builtin::SourceCorr:
    case Builtin::SourceTheta:
    case Builtin::SourcePhi:
        return source_function(static_cast<Builtin>(b), k, at);
    default:
        break;
    }
    double x[3];
    const int n = builtin_info(static_cast<Builtin>(b)).min_args; // the pure ones: 1 to 3
    for (int i = 0; i < n; ++i)
        x[i] = arg(i);
    return math(static_cast<Builtin>(b), x);
}

namespace {

// The built-ins that are functions of their arguments' values alone, at x[0..min_args): the
// library's result, not yet checked.
double builtin_value(Builtin b, const double* x) {
    double r = 0;
    switch (b) {
    case Builtin::Acos:
        r = std::acos(x[0]);
        break;
    case Builtin::Asin:
        r = std::asin(x[0]);
        break;
    case Builtin::Atan:
        r = std::atan(x[0]);
        break;
    case Builtin::Atan2:
        r = std::atan2(x[0], x[1]);
        break;
    case Builtin::Ceil:
        r = std::ceil(x[0]);
        break;
    case Builtin::Cos:
        r = std::cos(x[0]);
        break;
    case Builtin::Exp:
        r = std::exp(x[0]);
        break;
    case Builtin::Floor:
        r = std::floor(x[0]);
        break;
    case Builtin::Log:
        r = std::log(x[0]);
        break;
    case Builtin::Log10:
        r = std::log10(x[0]);
        break;
    case Builtin::Rand:
        r = cal_rand(x[0]);
        break;
    case Builtin::Sin:
        r = std::sin(x[0]);
        break;
    case Builtin::Sqrt:
        r = std::sqrt(x[0]);
        break;
    case Builtin::Tan:
        r = std::tan(x[0]);
        break;
    case Builtin::Erf:
        r = std::erf(x[0]);
        break;
    case Builtin::Erfc:
        r = std::erfc(x[0]);
        break;
    case Builtin::Noise3:
        r = perlin_noise(x[0], x[1], x[2]);
        break;
    case Builtin::Noise3x:
        r = perlin_noise_slope(x[0], x[1], x[2], 0);
        break;
    case Builtin::Noise3y:
        r = perlin_noise_slope(x[0], x[1], x[2], 1);
        break;
    case Builtin::Noise3z:
        r = perlin_noise_slope(x[0], x[1], x[2], 2);
        break;
    case Builtin::Fnoise3:
        r = fractal_noise(x[0], x[1], x[2]);
        break;
    default:
        throw Error(ErrorKind::Internal, "math(): not a pure built-in");
    }
    return r;
}

} // namespace

double Evaluator::math(Builtin b, const double* x) {
    const double r = builtin_value(b, x);
    if (std::isfinite(r)) return r; // the name only for the warning
    return checked(r, builtin_info(b).name);
}

// The code of an entry (Program::Code): a stack of values, each operation on its top. The host
// warns, computes built-ins, variables and subtrees: the Evaluator, or for code without
// variables and subtrees (most patterns) the bare Context, with no evaluator to set up.
template <class Host>
double run_code(const Program::Code* c, const double* chan_, Host& host) {
    double st[Program::kCodeStack];
    int sp = 0;
    for (;; ++c) {
        switch (c->op) {
        case Program::CNum:
            st[sp++] = c->num;
            break;
        case Program::CChan:
            st[sp++] = chan_[c->a];
            break;
        case Program::CChanAddNum:
            st[sp++] = chan_[c->a] + c->num;
            break;
        case Program::CChanSubNum:
            st[sp++] = chan_[c->a] - c->num;
            break;
        case Program::CChanMulNum:
            st[sp++] = chan_[c->a] * c->num;
            break;
        case Program::CChanDivNum:
            st[sp++] = chan_[c->a] / c->num;
            break;
        case Program::CNeg:
            st[sp - 1] = -st[sp - 1];
            break;
        case Program::CAdd:
            --sp;
            st[sp - 1] = st[sp - 1] + st[sp];
            break;
        case Program::CSub:
            --sp;
            st[sp - 1] = st[sp - 1] - st[sp];
            break;
        case Program::CMul:
            --sp;
            st[sp - 1] = st[sp - 1] * st[sp];
            break;
        case Program::CDiv:
            --sp;
            if (st[sp] == 0.0) {
                host.warn("Division by zero");
                st[sp - 1] = 0;
            } else {
                st[sp - 1] = st[sp - 1] / st[sp];
            }
            break;
        case Program::CPow: {
            --sp;
            const double r = std::pow(st[sp - 1], st[sp]);
            if (!std::isfinite(r)) {
                host.warn("Illegal power");
                st[sp - 1] = 0;
            } else {
                st[sp - 1] = r;
            }
            break;
        }
        case Program::CAddNum:
            st[sp - 1] = st[sp - 1] + c->num;
            break;
        case Program::CSubNum:
            st[sp - 1] = st[sp - 1] - c->num;
            break;
        case Program::CNumSub:
            st[sp - 1] = c->num - st[sp - 1];
            break;
        case Program::CMulNum:
            st[sp - 1] = st[sp - 1] * c->num;
            break;
        case Program::CDivNum:
            st[sp - 1] = st[sp - 1] / c->num;
            break;
        case Program::CMath: {
            sp -= c->nargs;
            st[sp] = host.math(static_cast<Builtin>(c->a), st + sp);
            ++sp;
            break;
        }
        case Program::CVar:
            st[sp++] = host.variable(c->a);
            break;
        case Program::CTree:
            st[sp++] = host.node(c->node);
            break;
        case Program::CEnd:
            return st[0];
        }
    }
}

// The Evaluator as the code's host.
struct EvalHost {
    Evaluator& ev;
    void warn(const std::string& what) { ev.warn(what); }
    double math(Builtin b, const double* x) { return ev.math(b, x); }
    double variable(int v) { return ev.variable(v); }
    double node(std::uint32_t i) { return ev.node(i); }
};

// The Context alone, for pure code (Program::code_pure_): warnings as the Evaluator gives them.
struct PureHost {
    Context& ctx;
    void warn(const std::string& what) { ctx.warn(what); }
    double math(Builtin b, const double* x) {
        const double r = builtin_value(b, x);
        if (std::isfinite(r)) return r;
        warn(std::string(builtin_info(b).name) +
             (std::isnan(r) ? "(): domain error" : "(): range error"));
        return 0;
    }
    double variable(int) { throw Error(ErrorKind::Internal, "pure code read a variable"); }
    double node(std::uint32_t) { throw Error(ErrorKind::Internal, "pure code held a subtree"); }
};

double Evaluator::run(std::uint32_t start, std::uint32_t entry) {
    c_.depth_ = 0;
    c_.nodes_deep_ = 0;
    nest(nodes_[entry].loc, nodes_[entry].depth); // bounds what CTree operations open below
    EvalHost host{*this};
    return run_code(p_.code_.data() + start, chan_, host);
}

double run_pure_code(const Program& p, Context& ctx, std::uint32_t start) {
    if (ctx.chan.size() < p.channels()) ctx.chan.resize(p.channels(), 0.0);
    PureHost host{ctx};
    return run_code(p.code_.data() + start, ctx.chan.data(), host);
}

double run_shape(const Program& p, Context& ctx, const Program::Shape& s) {
    if (ctx.chan.size() < p.channels()) ctx.chan.resize(p.channels(), 0.0);
    const double* chan = ctx.chan.data();
    double x[3];
    for (int i = 0; i < s.nargs; ++i) {
        const Program::Code& c = s.arg[i];
        switch (c.op) {
        case Program::CChan:
            x[i] = chan[c.a];
            break;
        case Program::CChanAddNum:
            x[i] = chan[c.a] + c.num;
            break;
        case Program::CChanSubNum:
            x[i] = chan[c.a] - c.num;
            break;
        case Program::CChanMulNum:
            x[i] = chan[c.a] * c.num;
            break;
        case Program::CChanDivNum:
            x[i] = chan[c.a] / c.num;
            break;
        default: // CNum
            x[i] = c.num;
            break;
        }
    }
    PureHost host{ctx};
    double r = host.math(static_cast<Builtin>(s.fn), x);
    for (int i = 0; i < s.nposts; ++i) {
        const Program::Code& c = s.post[i];
        switch (c.op) {
        case Program::CNeg:
            r = -r;
            break;
        case Program::CAddNum:
            r = r + c.num;
            break;
        case Program::CSubNum:
            r = r - c.num;
            break;
        case Program::CNumSub:
            r = c.num - r;
            break;
        case Program::CMulNum:
            r = r * c.num;
            break;
        default: // CDivNum, never by 0
            r = r / c.num;
            break;
        }
    }
    return r;
}

namespace {

// The code made for the commonest shapes: the operand form (one for all arguments), the count
// and the arithmetic after are constants, so nothing is dispatched per operation.
template <Builtin B>
double math_of(const double* x, int) {
    if constexpr (B == Builtin::Noise3) return perlin_noise(x[0], x[1], x[2]);
    return builtin_value(B, x);
}

template <Program::CodeOp Op>
inline double operand(const Program::Code& c, const double* chan) {
    if constexpr (Op == Program::CChan) return chan[c.a];
    if constexpr (Op == Program::CChanDivNum) return chan[c.a] / c.num;
    if constexpr (Op == Program::CChanMulNum) return chan[c.a] * c.num;
    if constexpr (Op == Program::CChanAddNum) return chan[c.a] + c.num;
    return chan[c.a] - c.num; // CChanSubNum
}

enum class Posts { None, Mul, MulAdd, Add };

template <int N, Program::CodeOp Op>
[[gnu::always_inline]] inline void shape_args(const Program::Shape& s, const double* chan, double* x) {
    for (int i = 0; i < N; ++i)
        x[i] = operand<Op>(s.arg[i], chan);
}

template <Posts P>
[[gnu::always_inline]] inline double shape_finish(const Program::Shape& s, Context& ctx, const double* x) {
    double r = s.math(x, s.math_arg);
    if (!std::isfinite(r)) {
        PureHost host{ctx};
        r = host.math(static_cast<Builtin>(s.fn), x); // the warning, and 0
    }
    if constexpr (P == Posts::Mul || P == Posts::MulAdd) r = r * s.post[0].num;
    if constexpr (P == Posts::MulAdd) r = r + s.post[1].num;
    if constexpr (P == Posts::Add) r = r + s.post[0].num;
    return entry_result(r, ctx);
}

// One call for the shape's arguments and its arithmetic (the two parts inlined: the hot path).
template <int N, Program::CodeOp Op, Posts P>
double run_shape_as(const Program& p, const Program::Shape& s, Context& ctx) {
    if (ctx.chan.size() < p.channels()) ctx.chan.resize(p.channels(), 0.0);
    double x[3];
    shape_args<N, Op>(s, ctx.chan.data(), x);
    return shape_finish<P>(s, ctx, x);
}

double run_shape_any(const Program& p, const Program::Shape& s, Context& ctx) {
    return entry_result(run_shape(p, ctx, s), ctx);
}

using ShapeRun = double (*)(const Program&, const Program::Shape&, Context&);

// Sets the shape's run (and its two steps) for its arithmetic after the built-in.
template <int N, Program::CodeOp Op>
ShapeRun runner_for_posts(Program::Shape& s) {
    const auto post = [&](int i) { return s.post[i].op; };
    auto as = [&](auto posts) -> ShapeRun {
        constexpr Posts P = decltype(posts)::value;
        s.args = shape_args<N, Op>;
        s.finish = shape_finish<P>;
        return run_shape_as<N, Op, P>;
    };
    if (s.nposts == 0) return as(std::integral_constant<Posts, Posts::None>());
    if (s.nposts == 1 && post(0) == Program::CMulNum)
        return as(std::integral_constant<Posts, Posts::Mul>());
    if (s.nposts == 1 && post(0) == Program::CAddNum)
        return as(std::integral_constant<Posts, Posts::Add>());
    if (s.nposts == 2 && post(0) == Program::CMulNum && post(1) == Program::CAddNum)
        return as(std::integral_constant<Posts, Posts::MulAdd>());
    return run_shape_any;
}

template <int N>
ShapeRun runner_for_operands(Program::Shape& s) {
    const Program::CodeOp op = s.arg[0].op;
    for (int i = 1; i < N; ++i)
        if (s.arg[i].op != op) return run_shape_any;
    switch (op) {
    case Program::CChan:
        return runner_for_posts<N, Program::CChan>(s);
    case Program::CChanAddNum:
        return runner_for_posts<N, Program::CChanAddNum>(s);
    case Program::CChanSubNum:
        return runner_for_posts<N, Program::CChanSubNum>(s);
    case Program::CChanMulNum:
        return runner_for_posts<N, Program::CChanMulNum>(s);
    case Program::CChanDivNum:
        return runner_for_posts<N, Program::CChanDivNum>(s);
    default:
        return run_shape_any;
    }
}

} // namespace

void shape_runner(Program::Shape& s) {
    s.run = nullptr;
    s.math = nullptr;
    s.args = nullptr;
    s.finish = nullptr;
    switch (static_cast<Builtin>(s.fn)) {
#define QSR_MATH(b)                                                                              \
    case Builtin::b:                                                                             \
        s.math = math_of<Builtin::b>;                                                            \
        break;
        QSR_MATH(Acos)
        QSR_MATH(Asin)
        QSR_MATH(Atan)
        QSR_MATH(Atan2)
        QSR_MATH(Ceil)
        QSR_MATH(Cos)
        QSR_MATH(Exp)
        QSR_MATH(Floor)
        QSR_MATH(Log)
        QSR_MATH(Log10)
        QSR_MATH(Rand)
        QSR_MATH(Sin)
        QSR_MATH(Sqrt)
        QSR_MATH(Tan)
        QSR_MATH(Erf)
        QSR_MATH(Erfc)
        QSR_MATH(Noise3)
    case Builtin::Noise3x:
    case Builtin::Noise3y:
    case Builtin::Noise3z:
        s.math = perlin_noise_slope_at;
        s.math_arg = s.fn - static_cast<int>(Builtin::Noise3x);
        break;
    case Builtin::Fnoise3:
        s.math = fractal_noise_at(); // the processor's build, chosen here once
        break;
#undef QSR_MATH
    default:
        return; // not a built-in of its arguments alone
    }
    switch (s.nargs) {
    case 1:
        s.run = runner_for_operands<1>(s);
        break;
    case 2:
        s.run = runner_for_operands<2>(s);
        break;
    case 3:
        s.run = runner_for_operands<3>(s);
        break;
    default:
        s.run = run_shape_any;
        break;
    }
}

// rt/func.c's photometric helpers for light source distributions, in terms of the channels.
double Evaluator::source_function(Builtin b, const std::uint32_t* k, std::uint32_t at) {
    if (folding_) throw FoldAbort{false};
    const std::vector<double>& ch = c_.chan;
    constexpr double kPi = 3.14159265358979323846;
    if (b == Builtin::SourceTheta) {
        double dz = ch[kDz];
        if (dz >= 1.) return 0.;
        if (dz <= -1.) return 180.;
        return 180. / kPi * std::acos(dz);
    }
    if (b == Builtin::SourcePhi) {
        double angle = 180. / kPi * std::atan2(-ch[kDy], -ch[kDx]);
        if (angle < 0) angle += 360.;
        switch (static_cast<int>(node(k[0]) + .5)) {
        case 90: // quadrilateral symmetry
            if (angle >= 180.) angle -= 180.;
            return angle < 90. ? angle : 180. - angle;
        case 180:
            return angle < 180. ? angle : 360. - angle; // bilateral symmetry
        case 360:
            return angle;
        }
        fail(at, "bad argument to source_phi()");
    }
    const std::vector<double>& ra = p_.real_args_;
    auto rarg = [&](int i) { return ra[i - 1]; };
    double adj = node(k[0]);
    if (ra.size() > 1) adj *= rarg(1);
    if (adj <= 0) return 0.;
    auto need = [&](std::size_t n) {
        if (ra.size() < n) fail(at, "source_corr(): missing real argument(s)");
    };
    double den = 1;
    switch (static_cast<int>(node(k[1]) + .5)) {
    case 0:
        return adj; // no geometric correction
    case 1:
        den = ch[kRdot];
        break; // flat emitter
    case 2:    // box source
        need(4);
        den = std::fabs(ch[kDx]) * rarg(3) * rarg(4) + std::fabs(ch[kDy]) * rarg(2) * rarg(4) +
              std::fabs(ch[kDz]) * rarg(2) * rarg(3);
        break;
    case 3: { // box source seen from nearby: projected area from the shadow ray's origin
        need(4);
        double ts = ch[kTs];
        den = 0;
        const int dir[3] = {kDx, kDy, kDz}, pos[3] = {kPx, kPy, kPz};
        for (int i = 0; i < 3; ++i) {
            double d = std::fabs(ch[pos[i]] - ch[dir[i]] * ts) - rarg(2 + i) * .5;
            double a = rarg(2 + (i + 1) % 3) * rarg(2 + (i + 2) % 3);
            if (d > 0) den += d * a;
        }
        adj *= ts;
        break;
    }
    case 4: { // cylinder
        need(3);
        double d = ch[kDz];
        if (d >= 1.) d = 1. - 1e-7;
        den = rarg(2) * rarg(3) * std::sqrt(1. - d * d) +
              .25 * kPi * rarg(2) * rarg(2) * std::fabs(d);
        break;
    }
    default:
        fail(at, "illegal second argument to source_corr()");
    }
    if (den == 0) {
        warn("Division by zero");
        return 0;
    }
    return checked(adj / den, "source_corr");
}

} // namespace rt::cal
