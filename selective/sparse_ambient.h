// sparse_ambient.h: the ambient cache made to work for sparse samples: a first pass computes the
// indirect light at anchor samples about N pixels apart; the other samples take the cache's
// value where a record reaches them, else interpolate the anchors around them on the same surface,
// and only where neither exists make a record of their own.
#pragma once
#include "selective/anchor_store.h"
#include "selective/plan.h"
#include "selective/plan_render.h"
#include "selective/timed_ambient.h"
#include "rtrace_core/ambient.h"

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace qsr {

class SparseAmbient : public rt::Ambient, public SampleHook {
  public:
    // inner: the ambient calculation for the renderer's options (an IrradianceCache); spacing:
    // the anchor grid in pixels (the plan's anchors, see choose_anchors()).
    SparseAmbient(const rt::Renderer& r, std::unique_ptr<rt::Ambient> inner, int width, int height,
                  int spacing);

    rt::Color multambient(rt::Ray& r, const rt::Vec3& normal, const rt::Color& coef) override;
    size_t records() const override { return inner_->records(); }
    std::string report() const override;
    void finish() override { inner_->finish(); }
    std::vector<std::string> warnings() const override { return inner_->warnings(); }

    void begin(const rt::Sample& s, bool first) override;
    void end() override;
    void rows_done(bool first_pass, int row) override;

    // Whether these options have a cache to share (-ab > 0 with -aa > 0).
    static bool applies(const rt::RenderOptions& o) { return o.ab > 0 && o.aa > 0; }

  private:
    std::unique_ptr<rt::Ambient> inner_;
    rt::IrradianceCache* cache_; // inner_, when it is the cache (else null: no sharing)
    int w_, h_, spacing_, cw_, ch_;
    // Anchor values by spacing x spacing cell, from the first pass to the end: in memory while
    // their rows are traced, else in the store's temporary file (anchor_store.h).
    mutable AnchorStore store_; // read by gather(): rows loaded as they are asked for
    std::vector<uint8_t> excluded_;         // by material index: -ae/-ai
    double cos_max_ = 0, max_dist_ = 0;
    std::atomic<uint64_t> n_anchor_{0}, n_exact_{0}, n_interp_{0}, n_own_{0};

    // The anchors usable at a point (offsets from it, values, inverse-square weights) and their
    // first-order fit there.
    static constexpr int kMaxAnchors = 64;
    struct Anchors {
        rt::Vec3 at;
        int count = 0;
        rt::Vec3 d[kMaxAnchors];
        rt::Color v[kMaxAnchors];
        double w[kMaxAnchors];
        rt::Color fit() const;
    };
    Anchors gather(const rt::Vec3& p, const rt::Vec3& normal, int surf, int cx, int cy) const;

    bool primary_hit(const rt::Ray& r) const;
};

// Marks the plan's anchors for the ambient cache: in each spacing x spacing block of the picture,
// the sample of the largest leaf in it (the first in plan order among equals). They are traced
// in a first pass over the whole picture (render_plan). A plan made as it is traced (streamed)
// is left alone: it makes the same choice itself (PlanStream::set_anchors).
void choose_anchors(Plan& plan, int spacing);

// The ambient calculation of a render put in place of the renderer's own (which goes first: one
// -af file open at a time). With `anchored` (a quadtree plan traced here), its anchors are chosen
// (spacing pixels apart) and a SparseAmbient computes the indirect light, which render_plan must
// be told as the hook; with `timed`, a TimedAmbient outside it adds up the time for the -t report.
// Changes nothing when neither is asked.
struct AmbientChain {
    SampleHook* hook = nullptr;
    TimedAmbient* timer = nullptr;
};
AmbientChain install_ambient(rt::Renderer& ren, Plan* anchored, int spacing, bool timed);

} // namespace qsr
