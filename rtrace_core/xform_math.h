// xform_math.h: Radiance transforms (xf.c's -t -rx -ry -rz -s -mx -my -mz -i) and how xform
// applies one to each scene record type.
#pragma once
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace rt {

// A similarity transform kept as Radiance keeps it (XF in xf.c): a 4x4 matrix for row vectors
// (p' = p M, translation in row 3) and the product of the scale factors, negative when the
// transform mirrors. Products are formed in Radiance's order so results agree to the last bit.
struct Transform {
    double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    double sca = 1.0;

    Vec3 point(const Vec3& p) const;  // multp3()
    Vec3 vector(const Vec3& v) const; // multv3(): no translation, lengths scale by scale()
    double scale() const { return std::fabs(sca); }
    bool mirrors() const { return sca < 0; }
    // This transform followed by `next` (multmat4(this, this, next)).
    Transform then(const Transform& next) const;
};

// Parses transform options from args[start..] by xf.c's rules: each "-i N" applies the options
// after it (up to the next -i) N times, the options before the first -i once. Stops at the first
// argument that is not a complete transform option and returns its index.
std::size_t parse_transform(const std::vector<std::string>& args, std::size_t start,
                            Transform& out);
// Says why args[i] does not start a transform option, for an error message
// (e.g. "-t needs 3 numbers" or "unknown option \"-q\"").
std::string transform_option_problem(const std::vector<std::string>& args, std::size_t i);
// Whether a word starts a transform option (-t -s -rx -ry -rz -mx -my -mz -i): in a pattern's or a
// function material's string arguments, it ends the expressions and files.
bool is_transform_option(const std::string& s);
// All of args as one transform; throws rt::Error (user) naming the first bad option.
Transform transform_from_args(const std::vector<std::string>& args);

// How xform treats a record type (the per-type functions of xform.c).
enum class XformKind {
    Default,    // arguments copied unchanged (most materials)
    Alias,      // "mod alias new old"
    Source,     // direction vector
    Sphere,     // sphere, bubble: centre, radius
    Polygon,    // vertices; order reversed when the transform mirrors
    Cone,       // cone, cup: two ends, two radii
    Cylinder,   // cylinder, tube: two ends, radius
    Ring,       // centre, normal, two radii
    AddXform,   // instance, mesh and function patterns: transform appended to string arguments
    Glow,       // maximum radius scales
    Spot,       // aim vector rotates and scales
    Dielectric, // transmission per unit length: c^(1/scale)
    Interface,  // as dielectric, both media
    Mist,       // extinction / scale; -n prefixes the named sources
    Text,       // anchor point, right and down vectors
};
struct SceneTypeInfo {
    XformKind kind;
    bool surface;        // false for modifiers (materials, patterns, textures, mixtures, alias)
    const char* inverse; // surface type with the opposite orientation (-I); null for modifiers
};
// The type's entry, or null when Radiance 6.1 has no such type.
const SceneTypeInfo* scene_type_info(const std::string& type);

// What xform does to every record (one command line's worth of options).
struct RecordXform {
    Transform xf;
    std::vector<std::string> xf_args; // the transform as written, appended to instances etc.
    std::string new_modifier;         // -m: modifier for every surface
    std::string id_prefix;            // -n: surface identifiers become prefix.id
    bool invert = false;              // -I: reverse every surface's orientation
};

// Transforms one record in place: modifier, type and identifier of surfaces, and the arguments
// of every type as stock xform does. rarg_text is rewritten to match rargs. Throws rt::Error
// (user, at rec.loc) for an unknown type or arguments that do not fit the type.
void transform_record(RawRecord& rec, const RecordXform& x);

} // namespace rt
