// cal_pattern.h: the host interface of the function language for the renderer: a pattern's
// expressions compiled against its .cal file and rayinit.cal, with its transform, evaluated
// per ray from the ray's values (stock's ray variables Dx..Lv).
#pragma once
#include "rtrace_core/cal/cal_files.h"
#include "rtrace_core/cal/cal_program.h"
#include "rtrace_core/vec.h"
#include "rtrace_core/xform_math.h"

#include <string>
#include <vector>

namespace rt::cal {

// What the renderer knows at a hit, in world coordinates.
struct RayState {
    Vec3 dir;               // ray direction (unit)
    Vec3 normal;            // surface normal at the hit (unit, facing as the renderer has it)
    Vec3 point;             // the hit point
    double dist = 0;        // distance from the eye along the ray path (T)
    double rdot = 0;        // cosine between ray and normal, -dir . normal (Rdot)
    double shadow_dist = 0; // length of this single ray (Ts)
    double u = 0, v = 0;    // local coordinates on meshes (Lu, Lv)
};

// The inverse of a similarity transform (stock's invxf result for the same options).
Transform inverse_transform(const Transform& t);
// t is the identity to the signs of its zeros (a -0 would change the signs of products), so
// applying it changes no value but the signs of zeros, as identity_vector gives them.
bool is_identity(const Transform& t);
// What t.vector(v) gives for the identity t, operation for operation, without the call.
inline Vec3 identity_vector(const Vec3& v) {
    return {(v.x * 1.0 + v.y * 0.0) + v.z * 0.0, (v.x * 0.0 + v.y * 1.0) + v.z * 0.0,
            (v.x * 0.0 + v.y * 0.0) + v.z * 1.0};
}

class Pattern {
  public:
    struct Spec {
        std::string file = ".";                  // the .cal file; "." for none
        std::vector<std::string> exprs;          // expressions (a name is an expression)
        std::vector<std::string> xform;          // transform options (-t -s -rx ... -i)
        std::vector<double> real_args;           // the primitive's real arguments: arg(1)..
        std::string source = "pattern";          // how errors name the expressions' place
        std::vector<std::string> extra_channels; // host-set names beyond the ray's
    };
    // Compiles once (at scene load); throws rt::Error naming the place of a problem.
    static Pattern compile(CalFiles& files, const Spec& spec);

    // Fills ctx from a ray and starts a new evaluation. world_to_object is the inverse of the
    // object's instance transform, when the object sits in an instance (stock's r->rox).
    void set_ray(Context& ctx, const RayState& ray,
                 const Transform* world_to_object = nullptr) const {
        if (identity_ && !world_to_object) {
            if (!ctx.reuse_channels(program_.channel_mask())) set_ray_untransformed(ctx, ray);
            return;
        }
        set_ray_transformed(ctx, ray, world_to_object);
    }
    // Entry i's value for the ray last set in ctx.
    double eval(Context& ctx, std::size_t i) const { return program_.eval(ctx, i); }
    void eval(Context& ctx, std::size_t first, std::size_t n, double* out) const {
        program_.eval(ctx, first, n, out);
    }
    const Program& program() const { return program_; }
    const Transform& to_pattern() const { return inverse_; }

  private:
    void set_ray_untransformed(Context& ctx, const RayState& ray) const;
    void set_ray_transformed(Context& ctx, const RayState& ray,
                             const Transform* world_to_object) const;
    Program program_;
    Transform inverse_;     // world (or object) to pattern space
    bool identity_ = false; // inverse_ is the identity
};

} // namespace rt::cal
