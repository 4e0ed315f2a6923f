// mat_func.h: the function language bound to a function material (plasfunc ... WGMDfunc): its
// expressions and function calls compiled once when the scene is read, as stock's getfunc() and
// setfunc() bind them, and the variables those materials set for their files (NxP NyP NzP
// RdotP CrP CgP CbP, m_brdf.c's list).
#pragma once
#include "rtrace_core/cal/cal_pattern.h"
#include "rtrace_core/cal/data_file.h"
#include "rtrace_core/vec.h"

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rt {

struct Material;
struct PatternModifier;
struct Ray;
struct Scene;
struct RawRecord;
class PatternSet;

// What a function material's reader gives: its compiled part, and the decoded numbers.
struct MatFunc {
    // The host-set variables, channels kStandardChannels+1.. of the program, and the arguments
    // of the function calls the materials make (stock's funvalue(name, n, args)).
    enum Extra : int { kNxP, kNyP, kNzP, kRdotP, kCrP, kCgP, kCbP, kArg0 };
    static constexpr int kMaxCallArgs = 5;

    cal::Pattern pattern;   // every entry below, in its order
    Transform to_world;     // function space to world (stock's fxp), for vectors such as u
    // Entries, by role (-1 when absent). plasfunc..transdata: value = the BRDF function of the
    // light direction (dx, dy, dz, omega), or for the data types of (data value, dx, dy, dz,
    // omega) with coords the data coordinates; BRTDfunc: refl/trans (3 each, colour
    // expressions), brtd (3 functions, -1 for "0" or a repeat: brtd_same says which);
    // plastic2..ashik2: ux uy uz; WGMDfunc: rs rs_u rs_v ts ts_u ts_v ux uy uz.
    int value = -1;
    std::vector<int> coords;
    int refl[3] = {-1, -1, -1}, trans[3] = {-1, -1, -1}, brtd[3] = {-1, -1, -1};
    int brtd_same[3] = {-1, -1, -1}; // brtd[i] == -1: the channel that gives its value (-1 = 0)
    int u[3] = {-1, -1, -1};
    int wg[6] = {-1, -1, -1, -1, -1, -1};
    std::shared_ptr<const cal::DataFile> data;
    // WGMDfunc: the modifiers of specular reflection, specular transmission and diffuse
    // transmission: a pattern chain (null: void, white), or the material's own (inherit).
    const PatternModifier* mods[3] = {nullptr, nullptr, nullptr};
    bool inherit[3] = {false, false, false};
    std::string mod_names[3];
    bool ts_literal_zero = false; // stock's first shadow test: sarg[5] is "0"
    bool wg_zero[2] = {false, false}; // rs, ts: a constant coefficient at most FTINY
    // What stock warns of while rendering (objerror WARNING), counted: a domain error in a
    // function ("compute error": that part was left out), and an orientation vector along the
    // normal with unequal roughnesses or powers ("illegal orientation vector").
    mutable std::atomic<std::uint64_t> compute_errors{0}, bad_orientations{0};

    // Sets the ray's variables in ctx from a hit seen with surface normal `normal` (its cosine
    // with the ray `rdot`), and the perturbed normal, its cosine and the colour of m_brdf.c's list.
    void bind(cal::Context& ctx, const Ray& r, const Vec3& normal, double rdot, const Vec3& pnorm,
              double pdot, const Color& pcolor) const;
    // Sets the call arguments (after bind) and starts a new evaluation.
    void set_args(cal::Context& ctx, const double* a, int n) const;
    double eval(cal::Context& ctx, int entry) const {
        return pattern.eval(ctx, static_cast<std::size_t>(entry));
    }
    // A direction from world space to function space (stock's multv3 by funcxf, / sca).
    Vec3 to_function(const Vec3& v) const;
    bool constant_zero(int entry) const; // a constant at most FTINY (stock's NUM test)
    // The orientation vector (entries u) in world space, for the hit bound in ctx: stock's
    // getacoords() before its cross products; 0 0 0 on a domain error.
    Vec3 orientation(cal::Context& ctx) const;
};

// A hit as a function material sees it (stock's raytexture(), then flipsurface() where `flip` and
// the ray meets the back, then raynormal()): the pattern colour, the texture's perturbation
// and the normals, all facing the ray when flipped.
struct FuncHit {
    Color pcol{1, 1, 1};
    Vec3 pert, ron, pnorm;
    double rod = 0, pdot = 0;
    bool tex = false, flipped = false;
};
FuncHit function_hit(const Scene& scene, const Material& m, const Ray& r, bool flip);

// A one-line summary of the warnings the function materials met while rendering ("" when none),
// for the tools' warnings beside pattern_warning().
std::string function_material_warning(const Scene& scene);

// A context for material functions, one per thread (no lock is taken while rendering).
cal::Context& material_context();

// True for the function material types (plasfunc ... WGMDfunc).
bool is_function_material(const std::string& type);
// Reads a function material record into m (m.type set by the caller): checks its argument
// counts, decodes its numbers, compiles its functions with the scene's files. `modifier` finds a
// pattern chain by name for WGMDfunc's modifiers (throws for an unknown name). Throws rt::Error
// (user or system) "what" for the caller to place.
void read_function_material(const RawRecord& r, Material& m, PatternSet& patterns,
                            const std::function<const PatternModifier*(const std::string&)>& modifier);

} // namespace rt
