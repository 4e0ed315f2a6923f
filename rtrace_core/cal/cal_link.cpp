// cal_link.cpp: compiles parsed definitions into a Program: resolves every name once (file,
// then global definitions, then channels and built-ins), compiles only what the entries reach,
// and folds constant subtrees.
#include "rtrace_core/cal/cal_builtins.h"
#include "rtrace_core/cal/cal_eval.h"
#include "rtrace_core/error.h"

#include <algorithm>
#include <cstring>
#include <map>

namespace rt::cal {

namespace {
const char* const kChannelNames[] = {
    nullptr, "Dx", "Dy", "Dz", "Nx", "Ny", "Nz", "Px", "Py", "Pz", "T",  "Rdot", "S",  "Tx",
    "Ty",    "Tz", "Ix", "Iy", "Iz", "Jx", "Jy", "Jz", "Kx", "Ky", "Kz", "Ts",   "Lu", "Lv"};
} // namespace

const char* channel_name(int channel) {
    return channel >= 1 && channel <= kStandardChannels ? kChannelNames[channel] : nullptr;
}

class Linker {
  public:
    Linker(Program& p, const Unit* global, const std::vector<const Unit*>& files,
           const CompileOptions& opt)
        : p_(p), global_(global), files_(files), opt_(opt) {
        p_.real_args_ = opt.real_args;
        p_.channels_ = kStandardChannels + 1 + opt.extra_channels.size();
    }

    void link(const std::vector<Ast>& entries) {
        for (const Ast& e : entries)
            p_.entry_.push_back(expr(e, nullptr, nullptr));
        // Definitions are compiled as they are first reached, so that recursion needs no
        // special case and unreached definitions (with names perhaps undefined) cost nothing.
        while (!pending_.empty()) {
            Pending job = pending_.back();
            pending_.pop_back();
            std::uint32_t body =
                expr(job.def->body, job.unit, job.def->is_function ? job.def : nullptr);
            if (job.def->is_function)
                p_.fn_[job.index].body = body;
            else
                p_.var_[job.index].body = body;
        }
        compute_depths();
        var_state_.assign(p_.var_.size(), 0);
        for (std::size_t i = 0; i < p_.var_.size(); ++i)
            fold_variable(static_cast<int>(i), 0);
        for (const auto& f : p_.fn_)
            fold(f.body, 0);
        for (std::uint32_t e : p_.entry_)
            fold(e, 0);
        compute_depths(); // folding only shortens the trees
        // Every channel a compiled node reads (nodes folded away leave theirs: a superset);
        // the photometric built-ins read the ray themselves.
        for (const Program::Node& n : p_.node_) {
            if (n.op == Program::Chan && n.a <= kStandardChannels) p_.channel_mask_ |= 1u << n.a;
            bool per_ray = (n.op == Program::Builtin &&
                            builtin_info(static_cast<Builtin>(n.a)).per_ray) ||
                           (n.op == Program::FuncRef && n.a < 0 &&
                            builtin_info(static_cast<Builtin>(-n.a - 1)).per_ray);
            if (per_ray) p_.channel_mask_ = ~0u;
        }
        fuse_operands();
        for (std::uint32_t e : p_.entry_) {
            const std::uint32_t code = code_of(e);
            p_.entry_code_.push_back(code);
            bool pure = code != Program::kNoCode;
            for (std::uint32_t c = code; pure && p_.code_[c].op != Program::CEnd; ++c)
                pure = p_.code_[c].op != Program::CVar && p_.code_[c].op != Program::CTree;
            p_.code_pure_.push_back(pure);
            p_.shape_.push_back(pure ? shape_of(code) : Program::Shape());
        }
        for (std::size_t i = 1; i < p_.shape_.size(); ++i) {
            Program::Shape& s = p_.shape_[i];
            const Program::Shape& before = p_.shape_[i - 1];
            bool same = s.finish && before.finish && s.nargs == before.nargs;
            for (int j = 0; same && j < s.nargs; ++j)
                same = s.arg[j].op == before.arg[j].op && s.arg[j].a == before.arg[j].a &&
                       std::memcmp(&s.arg[j].num, &before.arg[j].num, sizeof(double)) == 0;
            s.same_args = same;
        }
    }

  private:
    Program& p_;
    const Unit* global_;
    const std::vector<const Unit*>& files_;
    const CompileOptions& opt_;
    struct Pending {
        const Definition* def;
        const Unit* unit;
        int index;
    };
    std::vector<Pending> pending_;
    std::map<const Definition*, int> index_of_;
    std::vector<char> var_state_; // 0 unknown, 1 being folded, 2 done

    // A node's kids are always made before it (and a folded `if` takes a kid's place), so one
    // pass in index order sees every kid's depth before its parent's.
    void compute_depths() {
        for (Program::Node& n : p_.node_) {
            std::uint32_t d = 0;
            for (int j = 0; j < n.nkids; ++j)
                d = std::max(d, p_.node_[p_.kid_[n.kids + j]].depth);
            n.depth = d + 1;
        }
    }

    // The built-ins code may call directly: functions of their arguments' values alone.
    static bool is_math(Builtin b) {
        switch (b) {
        case Builtin::If:
        case Builtin::Select:
        case Builtin::Max:
        case Builtin::Min:
        case Builtin::Arg:
        case Builtin::SourceCorr:
        case Builtin::SourceTheta:
        case Builtin::SourcePhi:
            return false;
        default:
            return true;
        }
    }

    // Emits node i's code; sp: the stack's height before it, top: the highest it reaches.
    // A node whose evaluation can neither warn nor fail: a number or a ray channel (with a number).
    static bool cannot_warn(const Program::Node& n) {
        switch (n.op) {
        case Program::Num:
        case Program::Chan:
        case Program::ChanAddNum:
        case Program::ChanSubNum:
        case Program::ChanMulNum:
        case Program::ChanDivNum: return true;
        default: return false;
        }
    }

    void emit(std::uint32_t i, int sp, int& top) {
        const Program::Node& n = p_.node_[i];
        Program::Code c;
        c.node = i;
        c.a = n.a;
        c.num = n.num;
        auto kids = [&]() {
            for (int j = 0; j < n.nkids; ++j)
                emit(p_.kid_[n.kids + j], sp + j, top);
        };
        switch (n.op) {
        case Program::Num:
            c.op = Program::CNum;
            break;
        case Program::Chan:
            c.op = Program::CChan;
            break;
        case Program::ChanAddNum:
            c.op = Program::CChanAddNum;
            break;
        case Program::ChanSubNum:
            c.op = Program::CChanSubNum;
            break;
        case Program::ChanMulNum:
            c.op = Program::CChanMulNum;
            break;
        case Program::ChanDivNum:
            c.op = Program::CChanDivNum;
            break;
        case Program::Var:
            c.op = Program::CVar;
            break;
        case Program::Add:
        case Program::Sub:
        case Program::Mul:
        case Program::Div: {
            // One operand a number: the other's code, then one operation with the number.
            const Program::Node& x = p_.node_[p_.kid_[n.kids]];
            const Program::Node& y = p_.node_[p_.kid_[n.kids + 1]];
            const bool commutes = n.op == Program::Add || n.op == Program::Mul;
            std::uint32_t other = 0;
            bool num_first = false;
            if (y.op == Program::Num && !(n.op == Program::Div && y.num == 0)) {
                other = p_.kid_[n.kids];
                c.num = y.num;
            } else if (x.op == Program::Num && (commutes || n.op == Program::Sub)) {
                other = p_.kid_[n.kids + 1];
                c.num = x.num;
                num_first = true;
            } else if (n.op == Program::Div && !cannot_warn(x)) {
                // Stock evaluates the denominator first and skips the numerator where it is 0, so
                // the numerator's warnings and errors do not show there: the tree does the same.
                c.op = Program::CTree;
                break;
            } else {
                kids();
                c.op = n.op == Program::Add   ? Program::CAdd
                       : n.op == Program::Sub ? Program::CSub
                       : n.op == Program::Mul ? Program::CMul
                                              : Program::CDiv;
                break;
            }
            emit(other, sp, top);
            c.op = n.op == Program::Add   ? Program::CAddNum
                   : n.op == Program::Mul ? Program::CMulNum
                   : n.op == Program::Div ? Program::CDivNum
                   : num_first            ? Program::CNumSub
                                          : Program::CSubNum;
            break;
        }
        case Program::Neg:
        case Program::Pow:
            kids();
            c.op = n.op == Program::Neg ? Program::CNeg : Program::CPow;
            break;
        case Program::Builtin:
            if (is_math(static_cast<Builtin>(n.a)) &&
                n.nkids == builtin_info(static_cast<Builtin>(n.a)).min_args) {
                kids();
                c.op = Program::CMath;
                c.nargs = static_cast<std::uint8_t>(n.nkids);
                break;
            }
            c.op = Program::CTree;
            break;
        default:
            c.op = Program::CTree;
            break;
        }
        top = std::max(top, sp + 1);
        p_.code_.push_back(c);
    }

    // An entry's code, or kNoCode for a tree that is a single node or too deep for the stack.
    std::uint32_t code_of(std::uint32_t e) {
        if (p_.node_[e].nkids == 0 || p_.node_[e].depth > 200) return Program::kNoCode;
        const std::size_t start = p_.code_.size();
        int top = 0;
        emit(e, 0, top);
        if (top > Program::kCodeStack) {
            p_.code_.resize(start);
            return Program::kNoCode;
        }
        Program::Code end;
        end.op = Program::CEnd;
        end.node = e;
        p_.code_.push_back(end);
        return static_cast<std::uint32_t>(start);
    }

    // Pure code of Program::Shape's form: operands, one built-in of them, arithmetic with
    // numbers, the end.
    Program::Shape shape_of(std::uint32_t start) const {
        Program::Shape s;
        const Program::Code* c = p_.code_.data() + start;
        int n = 0;
        for (; n < 3; ++n, ++c) {
            const Program::CodeOp op = c->op;
            if (op != Program::CNum && op != Program::CChan && op != Program::CChanAddNum &&
                op != Program::CChanSubNum && op != Program::CChanMulNum &&
                op != Program::CChanDivNum)
                break;
            s.arg[n] = *c;
        }
        if (c->op != Program::CMath || c->nargs != n) return Program::Shape();
        s.fn = c->a;
        ++c;
        int m = 0;
        for (; m < 4 && c->op != Program::CEnd; ++m, ++c) {
            const Program::CodeOp op = c->op;
            if (op != Program::CNeg && op != Program::CAddNum && op != Program::CSubNum &&
                op != Program::CNumSub && op != Program::CMulNum && op != Program::CDivNum)
                return Program::Shape();
            s.post[m] = *c;
        }
        if (c->op != Program::CEnd) return Program::Shape();
        s.nargs = static_cast<std::int8_t>(n);
        s.nposts = static_cast<std::uint8_t>(m);
        shape_runner(s);
        return s;
    }

    // Arithmetic on a channel and a number becomes one node (the kids stay, unreferenced).
    void fuse_operands() {
        for (Program::Node& n : p_.node_) {
            if (n.nkids != 2) continue;
            const Program::Node& x = p_.node_[p_.kid_[n.kids]];
            const Program::Node& y = p_.node_[p_.kid_[n.kids + 1]];
            const bool commutes = n.op == Program::Add || n.op == Program::Mul;
            const Program::Node* chan = nullptr;
            const Program::Node* num = nullptr;
            if (x.op == Program::Chan && y.op == Program::Num)
                chan = &x, num = &y;
            else if (commutes && x.op == Program::Num && y.op == Program::Chan)
                chan = &y, num = &x;
            if (!chan) continue;
            Program::Op op;
            switch (n.op) {
            case Program::Add:
                op = Program::ChanAddNum;
                break;
            case Program::Sub:
                op = Program::ChanSubNum;
                break;
            case Program::Mul:
                op = Program::ChanMulNum;
                break;
            case Program::Div:
                if (num->num == 0) continue;
                op = Program::ChanDivNum;
                break;
            default:
                continue;
            }
            const int c = chan->a;
            const double v = num->num;
            n.op = op;
            n.a = c;
            n.num = v;
            n.nkids = 0;
        }
    }

    [[noreturn]] static void fail(const SrcLoc& at, const std::string& what) {
        throw Error(ErrorKind::User, at.str() + ": " + what);
    }

    std::uint32_t add(Program::Node n, const SrcLoc& at, const std::vector<std::uint32_t>& kids) {
        n.kids = static_cast<std::uint32_t>(p_.kid_.size());
        n.nkids = static_cast<std::uint16_t>(kids.size());
        p_.kid_.insert(p_.kid_.end(), kids.begin(), kids.end());
        n.loc = static_cast<std::uint32_t>(p_.loc_.size());
        p_.loc_.push_back(at);
        p_.node_.push_back(n);
        return static_cast<std::uint32_t>(p_.node_.size() - 1);
    }

    // The definition a name refers to from `unit` (null: an entry, which sees every file). A
    // trailing context mark (name`) asks for the global definition only.
    const Definition* lookup(std::string name, const Unit* unit, bool want_function,
                             const Unit** found_in) const {
        bool global_only = !name.empty() && name.back() == '`';
        if (global_only) name.pop_back();
        auto try_unit = [&](const Unit* u) -> const Definition* {
            if (!u) return nullptr;
            const Definition* d = u->find(name);
            // A call skips a variable of the name (stock then calls the library function).
            if (d && want_function && !d->is_function) return nullptr;
            if (d) *found_in = u;
            return d;
        };
        if (!global_only) {
            if (unit && unit != global_) {
                if (const Definition* d = try_unit(unit)) return d;
            } else if (!unit) {
                for (const Unit* f : files_)
                    if (const Definition* d = try_unit(f)) return d;
            }
        }
        return try_unit(global_);
    }

    int definition_index(const Definition* d, const Unit* u) {
        auto it = index_of_.find(d);
        if (it != index_of_.end()) return it->second;
        int index;
        if (d->is_function) {
            index = static_cast<int>(p_.fn_.size());
            p_.fn_.push_back({d->name, static_cast<int>(d->params.size()), d->constant, 0, d->loc});
        } else {
            index = static_cast<int>(p_.var_.size());
            p_.var_.push_back({d->name, 0, d->loc});
        }
        index_of_[d] = index;
        pending_.push_back({d, u, index});
        return index;
    }

    int channel_of(const std::string& name) const {
        for (int c = 1; c <= kStandardChannels; ++c)
            if (name == kChannelNames[c]) return c;
        for (std::size_t i = 0; i < opt_.extra_channels.size(); ++i)
            if (name == opt_.extra_channels[i]) return kStandardChannels + 1 + static_cast<int>(i);
        return 0;
    }

    static int param_of(const Definition* fn, const std::string& name) {
        if (!fn) return -1;
        for (std::size_t i = 0; i < fn->params.size(); ++i)
            if (fn->params[i] == name) return static_cast<int>(i);
        return -1;
    }

    std::uint32_t expr(const Ast& a, const Unit* unit, const Definition* fn) {
        Program::Node n;
        std::vector<std::uint32_t> kids;
        switch (a.kind) {
        case Ast::Num:
            n.op = Program::Num;
            n.num = a.num;
            return add(n, a.loc, kids);
        case Ast::Chan:
            if (a.chan < 1 || a.chan >= static_cast<int>(p_.channels_))
                fail(a.loc, "illegal channel number $" + std::to_string(a.chan));
            n.op = Program::Chan;
            n.a = a.chan;
            return add(n, a.loc, kids);
        case Ast::Neg:
            n.op = Program::Neg;
            break;
        case Ast::Add:
            n.op = Program::Add;
            break;
        case Ast::Sub:
            n.op = Program::Sub;
            break;
        case Ast::Mul:
            n.op = Program::Mul;
            break;
        case Ast::Div:
            n.op = Program::Div;
            break;
        case Ast::Pow:
            n.op = Program::Pow;
            break;
        case Ast::Name:
            return name(a, unit, fn);
        case Ast::Call:
            return call(a, unit, fn);
        }
        for (const Ast& k : a.kids)
            kids.push_back(expr(k, unit, fn));
        return add(n, a.loc, kids);
    }

    std::uint32_t name(const Ast& a, const Unit* unit, const Definition* fn) {
        Program::Node n;
        int param = param_of(fn, a.name);
        if (param >= 0) {
            n.op = Program::Param;
            n.a = param;
            return add(n, a.loc, {});
        }
        const Unit* in = nullptr;
        if (const Definition* d = lookup(a.name, unit, false, &in)) {
            n.op = d->is_function ? Program::FuncRef : Program::Var;
            n.a = definition_index(d, in);
            return add(n, a.loc, {});
        }
        if (int c = channel_of(a.name)) {
            n.op = Program::Chan;
            n.a = c;
            return add(n, a.loc, {});
        }
        Builtin b = find_builtin(a.name);
        if (b != Builtin::Count) { // a built-in passed by name, as in dot(D, N)
            n.op = Program::FuncRef;
            n.a = -static_cast<int>(b) - 1;
            return add(n, a.loc, {});
        }
        fail(a.loc, "undefined variable \"" + a.name + "\"");
    }

    std::uint32_t call(const Ast& a, const Unit* unit, const Definition* fn) {
        std::vector<std::uint32_t> kids;
        for (const Ast& k : a.kids)
            kids.push_back(expr(k, unit, fn));
        if (kids.size() > 60000) fail(a.loc, "too many arguments");
        Program::Node n;
        int param = param_of(fn, a.name);
        const Unit* in = nullptr;
        if (param >= 0) {
            n.op = Program::CallParam;
            n.a = param;
        } else if (const Definition* d = lookup(a.name, unit, true, &in)) {
            n.op = Program::Call;
            n.a = definition_index(d, in);
        } else {
            Builtin b = find_builtin(a.name);
            if (b == Builtin::Count) fail(a.loc, "undefined function \"" + a.name + "\"");
            const BuiltinInfo& info = builtin_info(b);
            if (static_cast<int>(kids.size()) < info.min_args)
                fail(a.loc, a.name + "(): too few arguments");
            if (!info.variadic && static_cast<int>(kids.size()) > info.min_args)
                fail(a.loc, a.name + "(): too many arguments");
            n.op = Program::Builtin;
            n.a = static_cast<int>(b);
        }
        return add(n, a.loc, kids);
    }

    // Folding: a subtree whose operands are all numbers becomes a number when evaluating it
    // reads no channel. A domain error there is an error in the file (stock's "bad constant
    // expression"), except inside '=' functions, which keep stock's warning at run time.
    bool try_value(std::uint32_t i, double* out, bool* bad) {
        Context fc;
        fc.folding_ = true;
        fc.budget_ = 100000;
        try {
            Evaluator ev(p_, fc);
            *out = ev.entry(i);
            return true;
        } catch (const FoldAbort& a) {
            *bad = a.bad;
        } catch (const Error&) {
            *bad = false; // left for run time, which reports it where it happens
        }
        return false;
    }

    void make_number(std::uint32_t i, double v) {
        Program::Node& n = p_.node_[i];
        n.op = Program::Num;
        n.num = v;
        n.nkids = 0;
    }

    void fold_variable(int v, int depth) {
        if (var_state_[v] != 0 || depth > 100) return;
        var_state_[v] = 1;
        fold(p_.var_[v].body, depth + 1);
        var_state_[v] = 2;
    }

    void fold(std::uint32_t i, int depth) {
        Program::Node n = p_.node_[i];
        const std::uint32_t* k = p_.kid_.data() + n.kids;
        bool all_numbers = true;
        for (int j = 0; j < n.nkids; ++j) {
            fold(k[j], depth);
            all_numbers = all_numbers && p_.node_[k[j]].op == Program::Num;
        }
        const SrcLoc& at = p_.loc_[n.loc];
        double v = 0;
        bool bad = false;
        switch (n.op) {
        case Program::Var:
            fold_variable(n.a, depth);
            if (var_state_[n.a] == 2 && p_.node_[p_.var_[n.a].body].op == Program::Num)
                make_number(i, p_.node_[p_.var_[n.a].body].num);
            return;
        case Program::Neg:
        case Program::Add:
        case Program::Sub:
        case Program::Mul:
        case Program::Div:
        case Program::Pow:
            if (n.op == Program::Div && p_.node_[k[1]].op == Program::Num &&
                p_.node_[k[1]].num == 0)
                fail(at, "divide by zero constant");
            if (!all_numbers) return;
            if (try_value(i, &v, &bad))
                make_number(i, v);
            else if (bad)
                fail(at, "bad constant expression");
            return;
        case Program::Builtin: {
            if (static_cast<Builtin>(n.a) == Builtin::If && p_.node_[k[0]].op == Program::Num) {
                // A constant condition picks its branch once and for all.
                p_.node_[i] = p_.node_[k[p_.node_[k[0]].num > 0 ? 1 : 2]];
                return;
            }
            if (!all_numbers || builtin_info(static_cast<Builtin>(n.a)).per_ray) return;
            if (try_value(i, &v, &bad))
                make_number(i, v);
            else if (bad)
                fail(at, "bad constant expression");
            return;
        }
        case Program::Call:
            if (!all_numbers) return;
            if (try_value(i, &v, &bad))
                make_number(i, v);
            else if (bad && p_.fn_[n.a].constant)
                fail(at, "bad constant expression");
            return;
        default:
            return;
        }
    }
};

Program Program::compile(const Unit* global, const std::vector<const Unit*>& files,
                         const std::vector<Ast>& entries, const CompileOptions& opt) {
    Program p;
    Linker(p, global, files, opt).link(entries);
    return p;
}

namespace {
double not_nan(double r, Context& ctx) {
    return entry_result(r, ctx);
}
double entry_value(const Program& p, Evaluator& ev, std::uint32_t code, std::uint32_t node,
                   Context& ctx) {
    return not_nan(code != Program::kNoCode ? ev.run(code, node) : ev.entry(node), ctx);
}
} // namespace

double Program::eval_entry(Context& ctx, std::size_t i) const {
    const Node& n = node_[entry_.at(i)];
    if (n.op == Num) return n.num;
    if (shape_[i].nargs >= 0) return not_nan(run_shape(*this, ctx, shape_[i]), ctx);
    if (code_pure_[i]) return not_nan(run_pure_code(*this, ctx, entry_code_[i]), ctx);
    Evaluator ev(*this, ctx);
    return entry_value(*this, ev, entry_code_[i], entry_[i], ctx);
}

void Program::eval_entries(Context& ctx, std::size_t first, std::size_t n, double* out) const {
    if (first + n > entry_.size()) throw Error(ErrorKind::Internal, "Program::eval: no such entry");
    std::size_t fast = first;
    while (fast < first + n && shape_[fast].run) {
        out[fast - first] = shape_[fast].run(*this, shape_[fast], ctx);
        ++fast;
    }
    if (fast == first + n) return;
    Evaluator ev(*this, ctx);
    for (std::size_t i = fast; i < first + n; ++i) {
        const Node& e = node_[entry_[i]];
        out[i - first] = e.op == Num                ? e.num
                         : shape_[i].nargs >= 0 ? not_nan(run_shape(*this, ctx, shape_[i]), ctx)
                         : code_pure_[i] ? not_nan(run_pure_code(*this, ctx, entry_code_[i]), ctx)
                                         : entry_value(*this, ev, entry_code_[i], entry_[i], ctx);
    }
}

bool Program::is_constant(std::size_t i) const {
    return node_[entry_.at(i)].op == Num;
}

} // namespace rt::cal
