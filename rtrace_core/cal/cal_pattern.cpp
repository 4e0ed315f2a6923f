// cal_pattern.cpp: compiling a pattern's expressions and turning a ray into channel values in
// the pattern's own space, as stock's chanvalue() does.
#include "rtrace_core/cal/cal_pattern.h"

#include "rtrace_core/error.h"

#include <cmath>

namespace rt::cal {

// For a similarity p' = p M + t with M = s R: p = (p' - t) M^T / s^2, and the scale is 1/|s|.
Transform inverse_transform(const Transform& t) {
    Transform inv;
    double s2 = t.sca * t.sca;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            inv.m[i][j] = t.m[j][i] / s2;
    for (int j = 0; j < 3; ++j) {
        double v = 0;
        for (int i = 0; i < 3; ++i)
            v -= t.m[3][i] * inv.m[i][j];
        inv.m[3][j] = v;
    }
    inv.sca = 1.0 / t.sca;
    return inv;
}

bool is_identity(const Transform& t) {
    const Transform unit;
    bool same = t.sca == 1.0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            same = same && t.m[i][j] == unit.m[i][j] && !std::signbit(t.m[i][j]);
    return same;
}

Pattern Pattern::compile(CalFiles& files, const Spec& spec) {
    Pattern p;
    std::shared_ptr<const Unit> global = files.global();
    std::shared_ptr<const Unit> file = files.unit(spec.file);
    std::vector<Ast> entries;
    for (const std::string& e : spec.exprs)
        entries.push_back(parse_expression(e, spec.source));
    CompileOptions opt;
    opt.real_args = spec.real_args;
    opt.extra_channels = spec.extra_channels;
    std::vector<const Unit*> units;
    if (file) units.push_back(file.get());
    p.program_ = Program::compile(global.get(), units, entries, opt);
    p.inverse_ = inverse_transform(transform_from_args(spec.xform));
    p.identity_ = is_identity(p.inverse_);
    return p;
}

// Only the channel groups the program reads are computed (the others keep older values, which
// it never reads): most patterns read the point alone.
namespace {
bool reads_any(std::uint32_t used, int from, int to) {
    return (used >> from & ((2u << (to - from)) - 1)) != 0;
}
} // namespace

// Without a transform: the ray's own values, as set_ray_transformed would give them for the
// identity, operation for operation (the products by 0 and sums with 0 decide the signs of
// zeros), without the transform's calls.
void Pattern::set_ray_untransformed(Context& ctx, const RayState& r) const {
    std::vector<double>& c = ctx.chan;
    if (c.size() < program_.channels()) c.resize(program_.channels(), 0.0);
    const std::uint32_t used = program_.channel_mask();
    auto vec = [](const Vec3& v, double* out) {
        const Vec3 w = identity_vector(v);
        out[0] = w.x, out[1] = w.y, out[2] = w.z;
    };
    if (reads_any(used, kDx, kDz)) vec(r.dir, &c[kDx]);
    if (reads_any(used, kNx, kNz)) vec(r.normal, &c[kNx]);
    if (reads_any(used, kPx, kPz)) {
        vec(r.point, &c[kPx]);
        c[kPx] += 0.0, c[kPy] += 0.0, c[kPz] += 0.0;
    }
    // One channel each, written where read (the mask is usually the point's alone).
    if (used >> kT & 1) c[kT] = r.dist * 1.0;
    if (used >> kRdot & 1) c[kRdot] = std::max(-1.0, std::min(1.0, r.rdot));
    if (used >> kS & 1) c[kS] = 1.0;
    if (reads_any(used, kTx, kKz))
        for (int j = 0; j < 3; ++j) {
            c[kTx + j] = 0.0;
            c[kIx + j] = j == 0 ? 1.0 : 0.0;
            c[kJx + j] = j == 1 ? 1.0 : 0.0;
            c[kKx + j] = j == 2 ? 1.0 : 0.0;
        }
    if (used >> kTs & 1) c[kTs] = r.shadow_dist * 1.0;
    if (used >> kLu & 1) c[kLu] = r.u;
    if (used >> kLv & 1) c[kLv] = r.v;
    ctx.filled_mask_ = ctx.filled_hit_ == ctx.hit ? ctx.filled_mask_ | used : used;
    ctx.filled_hit_ = ctx.hit;
    ctx.new_evaluation();
}

void Pattern::set_ray_transformed(Context& ctx, const RayState& r,
                                  const Transform* world_to_object) const {
    std::vector<double>& c = ctx.chan;
    if (c.size() < program_.channels()) c.resize(program_.channels(), 0.0);
    const std::uint32_t used = program_.channel_mask();
    auto any = [&](int from, int to) { return reads_any(used, from, to); };
    ctx.filled_hit_ = 0;
    Transform framed;
    if (world_to_object) framed = world_to_object->then(inverse_);
    const Transform& xf = world_to_object ? framed : inverse_;
    const double sca = std::fabs(xf.sca);
    if (any(kDx, kDz)) {
        const Vec3 d = xf.vector(r.dir) / sca;
        c[kDx] = d.x, c[kDy] = d.y, c[kDz] = d.z;
    }
    if (any(kNx, kNz)) {
        const Vec3 n = xf.vector(r.normal) / sca;
        c[kNx] = n.x, c[kNy] = n.y, c[kNz] = n.z;
    }
    if (any(kPx, kPz)) {
        const Vec3 p = xf.point(r.point);
        c[kPx] = p.x, c[kPy] = p.y, c[kPz] = p.z;
    }
    c[kT] = r.dist * sca;
    c[kRdot] = std::max(-1.0, std::min(1.0, r.rdot));
    c[kS] = sca;
    if (any(kTx, kKz))
        for (int j = 0; j < 3; ++j) {
            c[kTx + j] = xf.m[3][j];
            c[kIx + j] = xf.m[0][j] / sca;
            c[kJx + j] = xf.m[1][j] / sca;
            c[kKx + j] = xf.m[2][j] / sca;
        }
    c[kTs] = r.shadow_dist * sca;
    c[kLu] = r.u;
    c[kLv] = r.v;
    ctx.new_evaluation();
}

} // namespace rt::cal
