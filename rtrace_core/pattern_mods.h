// pattern_mods.h: patterns in front of materials (brightfunc, colorfunc, brightdata,
// colordata): compiled once when the scene is read, evaluated per hit to scale the material's
// colour (Radiance's raytexture() for patterns).
#pragma once
#include "rtrace_core/cal/cal_pattern.h"
#include "rtrace_core/cal/data_file.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rt {

struct Material;
struct Ray;
struct Scene;

struct PatternModifier {
    enum class Kind { BrightFunc, ColorFunc, BrightData, ColorData };
    Kind kind = Kind::BrightFunc;
    std::string type, name;
    SourceLoc loc;
    cal::Pattern pattern; // entries: the value(s), or the data coordinates then the function(s)
    std::vector<std::shared_ptr<const cal::DataFile>> data; // one, or three for colordata
    int ncoords = 0;                       // data coordinates (entries 0..ncoords-1)
    const PatternModifier* next = nullptr; // this pattern's own modifier (applied first)
};

// What a pattern sees of a hit, world space.
using PatternHit = cal::RayState;

// The patterns of one scene, and their function and data files (each read once).
class PatternSet {
  public:
    explicit PatternSet(cal::SearchPath path = cal::SearchPath::standard());
    static bool is_pattern_type(const std::string& type);
    // Compiles a pattern record modified by `next` (null for void). Throws rt::Error (user or
    // system) "file:line: type \"id\": what".
    const PatternModifier* add(const RawRecord& r, const PatternModifier* next);
    // The colour factor of a modifier chain at a hit (1 1 1 for null). Thread-safe.
    Color color(const PatternModifier* chain, const PatternHit& hit) const;
    // Domain errors met while evaluating (stock warns and uses 0): count and the first message.
    std::uint64_t warning_count() const { return warnings_.load(); }
    std::string first_warning() const;

  private:
    cal::CalFiles files_;
    std::vector<std::unique_ptr<PatternModifier>> mods_;
    std::map<std::string, std::shared_ptr<const cal::DataFile>> data_files_;
    mutable std::atomic<std::uint64_t> warnings_{0};
    mutable std::mutex warn_mutex_;
    mutable std::string first_warning_;
    void apply(const PatternModifier& m, const PatternHit& hit, Color& c) const;
    void evaluate(const PatternModifier& m, const PatternHit& hit, Color& c) const;
    int arity(const std::string& file, const std::string& fn); // parameters of a function
};

// The colour factor of a material's patterns for the ray's hit (Radiance's r->pcol after
// raytexture()): 1 1 1 for a material without patterns.
Color pattern_color(const Scene& scene, const Material& m, const Ray& r);
// A one-line summary of the domain errors the scene's patterns met while rendering, for the
// tools' warnings ("" when none): stock warns at each one and uses 0, as we do.
std::string pattern_warning(const Scene& scene);

} // namespace rt
