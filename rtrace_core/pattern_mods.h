// pattern_mods.h: patterns and textures in front of materials (brightfunc, colorfunc,
// brightdata, colordata, colorpict, brighttext, colortext; texfunc, texdata; the mixtures
// mixfunc, mixdata, mixpict, mixtext of two patterns): compiled once when the scene is read,
// evaluated per hit to scale the material's colour and perturb its normal (Radiance's
// raytexture() and raymixture()).
#pragma once
#include "rtrace_core/cal/cal_pattern.h"
#include "rtrace_core/cal/data_file.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rt {

class Font;
class TextPattern;
struct Material;
struct Ray;
struct Scene;

struct PatternModifier {
    // ColorData also serves colorpict (a picture's three channels as its data); the Mix kinds
    // mix their fore and back chains by a coefficient (MixText: by the text's foreground).
    enum class Kind {
        BrightFunc,
        ColorFunc,
        BrightData,
        ColorData,
        TexFunc,
        TexData,
        Text,
        MixFunc,
        MixData,
        MixText
    };
    Kind kind = Kind::BrightFunc;
    std::string type, name;
    SourceLoc loc;
    cal::Pattern pattern; // entries: the value(s), or the data coordinates then the function(s)
    std::vector<std::shared_ptr<const cal::DataFile>> data; // one, or three for colordata
    int ncoords = 0;                       // data coordinates (entries 0..ncoords-1)
    const PatternModifier* next = nullptr; // this pattern's own modifier (applied first)
    bool texture = false;                  // a texture here or further down the chain
    Transform to_world;                    // textures: pattern space to world, for the vector
    std::shared_ptr<const TextPattern> text; // brighttext, colortext, mixtext
    Color fore_color, back_color;            // brighttext, colortext: on and off the glyphs
    const PatternModifier* fore = nullptr;   // mixtures: the two chains (null for void)
    const PatternModifier* back = nullptr;
    // The chain from here, innermost first, where each of it is a brightfunc, colorfunc or
    // texfunc (empty otherwise): evaluated in one loop (PatternSet::color).
    std::vector<const PatternModifier*> flat;
    std::uint32_t flat_mask = 0; // the ray channels the patterns of flat read (Program's mask)
    bool world_identity = false; // to_world is the identity (cal::is_identity)
};

// What a pattern sees of a hit, world space.
using PatternHit = cal::RayState;

// The coordinates of an object inside instances (stock's r->rox), where the patterns of its own
// materials are evaluated: world to object and back.
struct ObjectFrame {
    Transform to_object, to_world;
};

// The patterns of one scene, and their function and data files (each read once).
class PatternSet {
  public:
    explicit PatternSet(cal::SearchPath path = cal::SearchPath::standard());
    static bool is_pattern_type(const std::string& type);
    // The pattern a mixture names (null for "void"); throws rt::Error for a name that is not a
    // pattern defined before it.
    using Lookup = std::function<const PatternModifier*(const std::string& name)>;
    // Compiles a pattern record modified by `next` (null for void). Throws rt::Error (user or
    // system) "file:line: type \"id\": what".
    const PatternModifier* add(const RawRecord& r, const PatternModifier* next,
                               const Lookup& lookup = {});
    // The colour factor of a modifier chain at a hit (1 1 1 for null), and with `pert` the sum of
    // its textures' normal perturbations (world space; Radiance's r->pert). Thread-safe.
    // With `frame`, the hit is inside instances and the patterns work in the object's frame.
    Color color(const PatternModifier* chain, const PatternHit& hit, Vec3* pert = nullptr,
                const ObjectFrame* frame = nullptr) const;
    // color() for a chain with a flat form (PatternModifier::flat), outside instances.
    Color color_flat(const PatternModifier& chain, const PatternHit& hit, Vec3* pert) const;
    // A mixture's coefficient at a hit (bounded to 0..1), its own sides left out: what weighs
    // the two materials of a mixture of materials.
    double coefficient(const PatternModifier& mix, const PatternHit& hit,
                       const ObjectFrame* frame = nullptr) const;
    // Domain errors met while evaluating (stock warns and uses 0): count and the first message.
    std::uint64_t warning_count() const { return warnings_.load(); }
    std::string first_warning() const;
    // The scene's function files, for the function materials (mat_func.h).
    cal::CalFiles& files() { return files_; }

  private:
    cal::CalFiles files_;
    std::vector<std::unique_ptr<PatternModifier>> mods_;
    std::map<std::string, std::shared_ptr<const cal::DataFile>> data_files_;
    std::map<std::string, std::shared_ptr<const Font>> fonts_;
    std::map<std::string, std::vector<std::shared_ptr<const cal::DataFile>>> pictures_;
    mutable std::atomic<std::uint64_t> warnings_{0};
    mutable std::mutex warn_mutex_;
    mutable std::string first_warning_;
    // Both return a mixture's coefficient (-1 for the other kinds). A null pert: the caller
    // has no use for the perturbation (a light), and textures are not evaluated.
    double apply(const PatternModifier& m, const PatternHit& hit, const ObjectFrame* frame,
                 Color& c, Vec3* pert) const;
    double evaluate(const PatternModifier& m, const PatternHit& hit, const ObjectFrame* frame,
                    Color& c, Vec3* pert) const;
    void mix(const PatternModifier& m, double coef, const PatternHit& hit,
             const ObjectFrame* frame, Color& c, Vec3* pert) const;
    void note_warnings(const PatternModifier& m, cal::Context& ctx, std::uint64_t before) const;
    int arity(const std::string& file, const std::string& fn); // parameters of a function
    // The readers of each family (pattern_mods.cpp, pattern_text.cpp, pattern_pict.cpp).
    void read_function(PatternModifier& m, const RawRecord& r, std::size_t first);
    void read_text(PatternModifier& m, const RawRecord& r);
    // A picture's red, green and blue as 2-D data (pattern_pict.cpp), each picture read once.
    const std::vector<std::shared_ptr<const cal::DataFile>>& picture(const std::string& name);
    std::shared_ptr<const cal::DataFile> data_file(const std::string& name);
};

// The colour factor of a material's patterns for the ray's hit (Radiance's r->pcol after
// raytexture()): 1 1 1 for a material without patterns.
// With `pert`, also the textures' normal perturbation (0 0 0 without textures).
Color pattern_color(const Scene& scene, const Material& m, const Ray& r, Vec3* pert = nullptr);
// A mixture of materials' coefficient at the ray's hit (MatType::Mixture), in the object's frame
// inside instances.
double mixture_coefficient(const Scene& scene, const Material& m, const Ray& r);
// Radiance's raynormal(): the normal `ron` (facing the ray: rod = -dir . ron > 0) perturbed by
// `pert`, into `pnorm`; returns its cosine with the ray, turned to the ray's side where the
// perturbation would flip the surface. An illegal (zero) normal falls back to ron.
double perturbed_normal(const Vec3& ron, double rod, const Vec3& pert, const Vec3& dir,
                        Vec3& pnorm);
// A one-line summary of the domain errors the scene's patterns met while rendering, for the
// tools' warnings ("" when none): stock warns at each one and uses 0, as we do.
std::string pattern_warning(const Scene& scene);

} // namespace rt
