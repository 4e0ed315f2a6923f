// ambient.h: the indirect calculation with rpict's -a options: Ward's irradiance cache with
// translational and rotational gradients (Ward, Rubinstein & Clear 1988; Ward & Heckbert 1992),
// or plain hemisphere sampling at every hit with -aa 0.
#pragma once
#include "rtrace_core/ambient_cache.h"
#include "rtrace_core/render.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace rt {

class AmbientFile;

// Deterministic sharing of the cache between threads (docs/ambient.md, "Threads"). A picture is
// rendered in work chunks that do not depend on the thread count: waves (bands of rows) of chunks
// (spans of a band), numbered across the picture (FrameRenderer::run_chunks). A record carries the
// chunk that made it, and chunk (w, k) sees only the records of its past cone, chunks (w', k')
// with w' < w and |k' - k| <= w - w', besides its own, those of earlier runs and those made
// outside chunks (read from an -af file, say); it is started only once chunks (w-1, k-1..k+1)
// are done, so everything in its cone exists. What it sees, and so every value it computes, is then a function of the picture
// alone, however the threads ran.
struct AmbientChunk {
    uint32_t wave = 0; // from 1 (0: no chunk: every record is seen, as without threads)
    uint32_t index = 0;
    uint32_t first_wave = 1; // of this run: records of earlier waves are all done and all seen
    uint32_t per_wave = 1; // chunks in a wave: after that many waves a whole wave is in the cone
    // Every chunk before (wave, index) in reading order is done below this key (chunk_key):
    // -af appends stop there, so the file holds the records in reading order.
    const std::atomic<uint64_t>* done_before = nullptr;
};
inline uint64_t chunk_key(uint32_t wave, uint32_t index) {
    return (static_cast<uint64_t>(wave) << 32) | index;
}

// While alive, the ambient calculation on this thread works for chunk c (scopes nest).
class AmbientChunkScope {
  public:
    explicit AmbientChunkScope(const AmbientChunk& c);
    ~AmbientChunkScope();
    AmbientChunkScope(const AmbientChunkScope&) = delete;
    AmbientChunkScope& operator=(const AmbientChunkScope&) = delete;

  private:
    struct Saved;
    Saved* saved_;
};

// One hemisphere evaluation (Radiance's doambient()).
struct HemisphereResult {
    Color value;       // cosine-weighted mean radiance (irradiance/pi), times the coefficient
    double radius = 0; // split-sphere radius after the gradient and -ar limits, over sqrt(weight)
    // -aH: radius is the one along udir (unit tangent), radius1 the one across it.
    double radius1 = 0;
    Vec3 udir;
    Vec3 gpos, gdir;   // translational (1/length) and rotational (1/radian) gradient over the value
    int cells = 0, rays = 0;
    bool ok = false;       // at least one sample
    bool complete = false; // every cell sampled: the value may be cached
};

class IrradianceCache : public Ambient {
  public:
    explicit IrradianceCache(const Renderer& r);
    ~IrradianceCache() override;

    Color multambient(Ray& r, const Vec3& normal, const Color& coef) override;
    size_t records() const override;
    std::string report() const override;
    void finish() override;
    std::vector<std::string> warnings() const override { return warnings_; }

    // The pieces, for tests. sample_hemisphere() samples around unit normal n at r's hit point
    // for ray weight wt; `cached` selects the cache's sampling (ray weight 0.5, at least 52 cells,
    // gradients) over -aa 0's (divisions follow the weight, coefficient coef).
    HemisphereResult sample_hemisphere(Ray& r, const Vec3& n, const Color& coef, double wt,
                                       bool cached) const;
    // Interpolated value (irradiance/pi) at r's hit point from the records usable there (in a
    // chunk: those it sees, added up in the order they were made); returns the sum of weights
    // (0: no record usable).
    double lookup(const Ray& r, const Vec3& n, Color& value) const;
    const AmbientCache* cache() const { return cache_.get(); }
    double min_radius() const { return minarad_; }
    double max_radius() const { return maxarad_; }
    // The options that change ambient values, as the -af header records them.
    static std::string options_string(const RenderOptions& o);

  private:
    const RenderOptions& opt_;
    double minarad_ = 0, maxarad_ = 0;
    std::vector<uint8_t> ambient_on_; // by material index: 0 = excluded by -ae/-ai
    std::unique_ptr<AmbientCache> cache_;
    std::unique_ptr<AmbientFile> file_;
    std::vector<std::string> warnings_;
    // -aw: log sum of stored values' brightness: of the records seen by every chunk (file,
    // other processes, made outside chunks), and by wave of the chunks' records, summed in the
    // order they were made once the wave is done (a chunk uses the waves all of whose chunks are
    // in its cone: the value does not depend on timing).
    std::atomic<double> avsum_{0};
    std::atomic<uint64_t> navsum_{0};
    struct LogValue {
        uint64_t key;
        uint32_t seq;
        double log;
    };
    mutable std::mutex aw_mu_;
    mutable std::vector<std::vector<LogValue>> aw_wave_;      // by wave: values not yet summed
    mutable std::vector<std::pair<double, uint64_t>> aw_sum_; // by wave: sum and count up to it
    // -af: records made here and not yet written; pending_kept_ were too new at the last append.
    std::mutex pend_mu_, sync_mu_;
    std::vector<AmbientRecord> pending_;
    size_t pending_kept_ = 0;
    bool finished_ = false;
    std::atomic<uint32_t> seq0_{0}; // order of the records seen by every chunk
    // counts for -t reports
    mutable Counter n_lookup_, n_hit_; // per lookup: a slot per thread (counter.h)
    mutable std::atomic<uint64_t> n_made_{0}, n_unstored_{0}, n_hemi_{0}, n_rays_{0};
    std::atomic<uint64_t> n_loaded_{0}, n_shared_{0};

    Color dumb(const Color& coef) const;
    bool make_record(Ray& r, const Vec3& n, Color& value);
    void store(const AmbientRecord& rec, bool from_file);
    std::pair<double, uint64_t> aw_sums(const AmbientChunk& c) const; // -aw: chunk c's sums
    void sync_file(bool wait);
};

} // namespace rt
