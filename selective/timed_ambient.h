// timed_ambient.h: the time a render spends in the ambient calculation, for the -t report.
#pragma once
#include "rtrace_core/ambient.h"

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace qsr {

// Wraps an ambient calculation and adds up the time spent in its outermost calls (the indirect
// light with everything its rays do: their own direct light included), over all threads.
class TimedAmbient : public rt::Ambient {
  public:
    TimedAmbient(const rt::Renderer& r, std::unique_ptr<rt::Ambient> inner)
        : rt::Ambient(r), inner_(std::move(inner)) {}
    rt::Color multambient(rt::Ray& r, const rt::Vec3& normal, const rt::Color& coef) override;
    size_t records() const override { return inner_->records(); }
    std::string report() const override { return inner_->report(); }
    void finish() override { inner_->finish(); }
    std::vector<std::string> warnings() const override { return inner_->warnings(); }
    double seconds() const { return static_cast<double>(ns_.load()) * 1e-9; }

  private:
    std::unique_ptr<rt::Ambient> inner_;
    std::atomic<uint64_t> ns_{0};
};

} // namespace qsr
