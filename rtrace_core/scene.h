// scene.h: the scene model after reading: materials (with alias and redefinition resolved) and
// surfaces.
#pragma once
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <memory>
#include <string>
#include <vector>

namespace rt {

struct PatternModifier;
class PatternSet;
struct MatFunc;

enum class SurfType { Polygon, Sphere, Bubble, Cone, Cup, Cylinder, Tube, Ring, Source };
enum class MatType {
    Plastic,
    Metal,
    Trans,
    Mirror,
    Glass,
    Dielectric,
    Interface,
    Light,
    Illum,
    Glow,
    Spotlight,
    Antimatter, // not a material: what it names is cut away inside its surfaces
    // The function materials (mat_func.h): their functions are in Material::func.
    PlasFunc,
    MetFunc,
    TransFunc,
    PlasData,
    MetData,
    TransData,
    BrtdFunc,
    Plastic2,
    Metal2,
    Trans2,
    Ashik2,
    WgmdFunc,
    // mixfunc, mixdata, mixpict or mixtext of two materials (mat_mixture.cpp).
    Mixture
};

const char* surf_type_name(SurfType t);
const char* mat_type_name(MatType t);

// A material definition. Every definition ever read is kept (surfaces point at the one that was
// current when they were read); an alias is a copy under its new name.
struct Material {
    MatType type = MatType::Plastic;
    std::string name;
    SourceLoc loc;
    std::vector<std::string> sargs;
    std::vector<double> rargs;
    int index = 0; // position in Scene::materials

    // Decoded arguments (meaning by type, see radiance-notes section 1b):
    Color color;                // rgb of plastic/metal/trans/mirror/glass transmissivity/dielectric
                                // transmission, emitted radiance of light/illum/glow/spotlight
    double spec = 0, rough = 0; // plastic, metal, trans
    double trans = 0, tspec = 0; // trans
    double rindex = 1.52;        // glass (default 1.52), dielectric n, interface inside n
    double hartmann = 0;         // dielectric
    Color color2;                // interface: outside transmission
    double rindex2 = 1;          // interface: outside n
    double maxrad = 0;           // glow
    double spot_angle = 0;       // spotlight full cone angle (degrees)
    Vec3 spot_dir;               // spotlight aim (length = focal distance)
    // Alternate material of illum/mirror ("void" = invisible / pass through), resolved when read.
    bool has_alt = false;
    const Material* alt = nullptr; // nullptr with has_alt = void
    // Patterns scaling the colour at each hit (Scene::patterns evaluates them); null for none.
    const PatternModifier* pattern = nullptr;
    // Antimatter: the modifiers whose surfaces vanish inside it, and the material that shows where
    // it cuts into one of them (its first modifier; nullptr = void, the cut is invisible).
    std::vector<const Material*> clips;
    const Material* clip_face = nullptr;
    // Function materials: their compiled functions and data (mat_func.h); null for the others.
    std::shared_ptr<const MatFunc> func;
    // Mixture: the two materials (null: void, the ray passes through) and the pattern whose
    // coefficient weighs the first (PatternSet::coefficient).
    const Material* mix_fore = nullptr;
    const Material* mix_back = nullptr;
    const PatternModifier* mix = nullptr;

    bool is_emitter() const {
        return type == MatType::Light || type == MatType::Illum || type == MatType::Glow ||
               type == MatType::Spotlight;
    }
};

struct Surface {
    SurfType type = SurfType::Polygon;
    std::string name;
    SourceLoc loc;
    const Material* mat = nullptr;
    int index = 0; // position in Scene::surfaces
    int64_t object = -1; // its object number as oconv counts them (the octree's, or the order read)

    // Polygon: vertices (counter-clockwise seen from the front), unit normal, plane offset
    // (dot(normal, p) = offset), area. Ring: normal, centre p0, radii r0 (inner) r1 (outer).
    std::vector<Vec3> verts;
    Vec3 normal;
    double offset = 0, area = 0;
    // Sphere/bubble: centre p0, radius r0. Cone/cup: ends p0 p1 with radii r0 r1. Cylinder/tube:
    // ends p0 p1, radius r0 = r1. Source: direction p0 (unit), angle (degrees) in r0.
    Vec3 p0, p1;
    double r0 = 0, r1 = 0;

    bool inward() const {
        return type == SurfType::Bubble || type == SurfType::Cup || type == SurfType::Tube;
    }
    bool is_flat() const { return type == SurfType::Polygon || type == SurfType::Ring; }
};

struct SceneReadOptions {
    std::string tools_dir;      // first on PATH for !commands (our genbox, xform)
    bool allow_commands = true; // false: a !command is an error (fuzzing, untrusted input)
};

struct Instance;    // instance.h
class OctreeOrder; // octree_order.h
class LazyOconvTree; // oconv_tree.h

struct Scene {
    std::vector<std::unique_ptr<Material>> materials;
    std::vector<Surface> surfaces;
    std::vector<std::string> files; // what was read, for headers
    // Bounding cube of the finite surfaces (Radiance's scene cube), for ambient resolution.
    Vec3 cube_min;
    double cube_size = 0;
    std::vector<std::string> warnings;
    // The patterns materials point at, with their function and data files.
    std::shared_ptr<PatternSet> patterns;
    // Instances of octrees and meshes (instance.h), apart from the surfaces: each is one primitive
    // of the hierarchy, with id surfaces.size() + its index.
    std::vector<std::shared_ptr<const Instance>> instances;
    // The tree of the octree the scene was read from (one octree, no other file): the order in
    // which stock tests the objects along a ray, for ties between coincident surfaces. Null for
    // scene files.
    std::shared_ptr<const OctreeOrder> octree;
    // For scene files (no octree read): the tree oconv would build from them, made the first
    // time a tie needs it (voxel_order() in oconv_tree.h asks for either).
    std::shared_ptr<const LazyOconvTree> oconv_tree;
};

// Reads and resolves scene files ("-" = stdin) in order, as oconv would. Throws rt::Error with
// "file:line: what" for every problem; unsupported Radiance types are named as such.
Scene read_scene(const std::vector<std::string>& files, const SceneReadOptions& opt);
// Builds a scene from records already read (an octree's or a mesh's own), `name` for headers.
Scene scene_from_records(std::vector<RawRecord> records, const std::string& name,
                         const SceneReadOptions& opt = {});
// Same, from text (tests).
Scene read_scene_text(const std::string& text, const std::string& name,
                      const SceneReadOptions& opt = {});

} // namespace rt
