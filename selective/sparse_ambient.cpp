// sparse_ambient.cpp: anchors for the ambient cache in a sparse render, chosen and used (see
// sparse_ambient.h).
#include "selective/sparse_ambient.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace qsr {
namespace {

// The sample a thread is tracing, set by render_plan through the SampleHook.
struct Current {
    int x = -1, row = -1;
    bool first = false;
};
thread_local Current t_current;

} // namespace

SparseAmbient::SparseAmbient(const rt::Renderer& r, std::unique_ptr<rt::Ambient> inner, int width,
                             int height, int spacing)
    : rt::Ambient(r), inner_(std::move(inner)), cache_(dynamic_cast<rt::IrradianceCache*>(inner_.get())),
      w_(width), h_(height), spacing_(std::max(1, spacing)), cw_((w_ + spacing_ - 1) / spacing_),
      ch_((h_ + spacing_ - 1) / spacing_), store_(cw_, ch_) {
    // -ae/-ai as the cache applies them: such surfaces get -av, never an anchor's value.
    const rt::RenderOptions& o = r.options();
    excluded_.assign(r.scene().materials.size(), 0);
    if (!o.ae.empty() || !o.ai.empty()) {
        const bool include = !o.ai.empty();
        const auto& names = include ? o.ai : o.ae;
        for (auto& m : r.scene().materials) {
            const bool listed = std::find(names.begin(), names.end(), m->name) != names.end();
            excluded_[m->index] = listed != include;
        }
    }
    // The cache's own limits for sharing a value: its angle for a primary ray, its largest radius.
    cos_max_ = std::cos(10.0 * rt::kPi / 180.0 + o.aa);
    max_dist_ = cache_ ? cache_->max_radius() : 0;
}

void SparseAmbient::begin(const rt::Sample& s, bool first) { t_current = Current{s.x, s.row, first}; }
void SparseAmbient::end() { t_current = Current{}; }

void SparseAmbient::rows_done(bool first_pass, int row) {
    // The first pass: cell rows wholly above `row` hold all their anchors. Later: samples below
    // `row` read the cell rows from the one above theirs on.
    if (first_pass)
        store_.commit_below(row >= h_ ? ch_ : row / spacing_);
    else
        store_.release_below(row / spacing_ - 1);
}

bool SparseAmbient::primary_hit(const rt::Ray& r) const {
    if (r.parent || r.amb_level != 0 || t_current.x < 0 || !cache_) return false;
    if (r.hit.surf < 0) return false;
    const rt::Material* m = rt::hit_material(ren_.scene(), r.hit);
    return !(m && excluded_[m->index]);
}

namespace {

// The symmetric 4x4 system of a first-order weighted fit, solved by Gaussian elimination with
// partial pivoting; false when it is singular.
bool solve4(double m[4][5]) {
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(m[r][c]) > std::fabs(m[piv][c])) piv = r;
        if (!(std::fabs(m[piv][c]) > 1e-300)) return false;
        if (piv != c)
            for (int k = 0; k < 5; ++k) std::swap(m[c][k], m[piv][k]);
        for (int r = c + 1; r < 4; ++r) {
            const double f = m[r][c] / m[c][c];
            for (int k = c; k < 5; ++k) m[r][k] -= f * m[c][k];
        }
    }
    for (int c = 3; c >= 0; --c) {
        for (int k = c + 1; k < 4; ++k) m[c][4] -= m[c][k] * m[k][4];
        m[c][4] /= m[c][c];
    }
    return std::isfinite(m[0][4]);
}

} // namespace

SparseAmbient::Anchors SparseAmbient::gather(const rt::Vec3& p, const rt::Vec3& normal, int surf, int cx,
                                             int cy) const {
    Anchors a;
    a.at = p;
    const int y0 = std::max(0, cy - 1), y1 = std::min(ch_ - 1, cy + 1);
    const AnchorStore::Row* rows[3];
    store_.rows(y0, y1, rows);
    for (int y = y0; y <= y1 && a.count < kMaxAnchors; ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(cw_ - 1, cx + 1); ++x)
            for (int k = 0, n = rows[y - y0]->count(x); k < n && a.count < kMaxAnchors; ++k) {
                const AnchorValue& v = rows[y - y0]->at(x)[k];
                if (v.surf != surf || rt::dot(v.n, normal) < cos_max_) continue;
                const rt::Vec3 d = v.p - p;
                const double d2 = rt::dot(d, d);
                if (d2 > max_dist_ * max_dist_) continue;
                a.d[a.count] = d;
                a.v[a.count] = v.v;
                a.w[a.count] = 1.0 / (d2 + 1e-12 * max_dist_ * max_dist_);
                ++a.count;
            }
    return a;
}

rt::Color SparseAmbient::Anchors::fit() const {
    rt::Color mean, lo(1e300), hi(-1e300);
    double wsum = 0;
    for (int i = 0; i < count; ++i) {
        mean += v[i] * w[i];
        wsum += w[i];
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[i][k]), hi[k] = std::max(hi[k], v[i][k]);
    }
    mean = mean * (1.0 / wsum); // Shepard's value: the fallback
    if (count < 3) return mean;
    // Normal equations of sum w (v - a - g.d)^2, with a small ridge on g: the anchors of one
    // surface span a plane (or a line), so g is fixed only within it.
    double A[4][4] = {}, trace = 0;
    for (int i = 0; i < count; ++i) {
        const double e[4] = {1.0, d[i].x, d[i].y, d[i].z};
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) A[r][c] += w[i] * e[r] * e[c];
    }
    trace = A[1][1] + A[2][2] + A[3][3];
    rt::Color out;
    for (int k = 0; k < 3; ++k) {
        double m[4][5];
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) m[r][c] = A[r][c] + (r == c && r > 0 ? 1e-3 * trace : 0.0);
            m[r][4] = 0;
        }
        for (int i = 0; i < count; ++i) {
            const double e[4] = {1.0, d[i].x, d[i].y, d[i].z};
            for (int r = 0; r < 4; ++r) m[r][4] += w[i] * e[r] * v[i][k];
        }
        out[k] = solve4(m) ? std::min(hi[k], std::max(lo[k], m[0][4])) : mean[k];
    }
    return out;
}

rt::Color SparseAmbient::multambient(rt::Ray& r, const rt::Vec3& normal, const rt::Color& coef) {
    if (!primary_hit(r)) return inner_->multambient(r, normal, coef);
    const int cx = t_current.x / spacing_, cy = t_current.row / spacing_;
    if (t_current.first) {
        // An anchor: the cache's own value, kept for the samples around it (no one reads its
        // cell before the first pass has ended).
        const rt::Color v = inner_->multambient(r, normal, rt::Color(1, 1, 1));
        store_.add(cx, cy, AnchorValue{r.hit.point, normal, r.hit.surf, v});
        n_anchor_.fetch_add(1, std::memory_order_relaxed);
        return coef * v;
    }
    // A record that reaches this point: the cache as it is.
    rt::Color v;
    const double w = cache_->lookup(r, normal, v);
    if (w > rt::kFtiny) {
        n_exact_.fetch_add(1, std::memory_order_relaxed);
        return coef * (v * (1.0 / w));
    }
    // Else the anchors of the cells around, on the same surface, facing the same way, within the
    // cache's largest radius, fitted by a plane (moving least squares with Shepard's inverse-square
    // weights): v(p) = a + g.(p - x), and the value here is a. A first-order fit follows the
    // irradiance's slope between anchors, where Shepard's weighted mean alone would hold each
    // anchor's value flat around it; it is clamped to the anchors' range, so it never overshoots.
    const Anchors near = gather(r.hit.point, normal, r.hit.surf, cx, cy);
    if (near.count > 0) {
        n_interp_.fetch_add(1, std::memory_order_relaxed);
        return coef * near.fit();
    }
    n_own_.fetch_add(1, std::memory_order_relaxed);
    return inner_->multambient(r, normal, coef);
}

std::string SparseAmbient::report() const {
    char b[256];
    std::snprintf(b, sizeof b,
                  "; sparse samples (-Ea %d): %llu anchor values, then %llu from records, %llu "
                  "interpolated from anchors, %llu computed",
                  spacing_, static_cast<unsigned long long>(n_anchor_.load()),
                  static_cast<unsigned long long>(n_exact_.load()),
                  static_cast<unsigned long long>(n_interp_.load()),
                  static_cast<unsigned long long>(n_own_.load()));
    return inner_->report() + b;
}

void choose_anchors(Plan& p, int spacing) {
    p.unit_first.clear();
    p.first_samples = 0;
    // A plan made as it is traced chooses the same anchors band by band (PlanStream::set_anchors).
    if (spacing <= 0 || p.mode != Mode::Quadtree || p.streamed) return;
    const int W = p.width, H = p.height;
    const int cw = (W + spacing - 1) / spacing, ch = (H + spacing - 1) / spacing;
    // The size of each sample's leaf, by pixel (a leaf holds exactly one sampled pixel).
    std::vector<int> size(static_cast<size_t>(W) * H, 0);
    for (const auto& l : p.leaves) {
        for (int r = l.row; r < l.row + l.h; ++r)
            for (int x = l.x; x < l.x + l.w; ++x)
                if (p.sampled[static_cast<size_t>(r) * W + x]) size[static_cast<size_t>(r) * W + x] = std::max(l.w, l.h);
    }
    std::vector<int> best(static_cast<size_t>(cw) * ch, 0);
    std::vector<long> pick(best.size(), -1);
    long k = 0;
    // Plan order is unit order, and within a unit by pixel: deterministic.
    for (size_t u = 0; u < p.unit_samples.size(); ++u)
        for (size_t i = 0; i < p.unit_samples[u].size(); ++i, ++k) {
            const rt::Sample& s = p.unit_samples[u][i];
            const size_t c = static_cast<size_t>(s.row / spacing) * cw + s.x / spacing;
            const int sz = size[static_cast<size_t>(s.row) * W + s.x];
            if (sz > best[c]) best[c] = sz, pick[c] = k;
        }
    std::vector<uint8_t> chosen(static_cast<size_t>(k), 0);
    for (long c : pick)
        if (c >= 0) chosen[static_cast<size_t>(c)] = 1;
    p.unit_first.resize(p.unit_samples.size());
    k = 0;
    for (size_t u = 0; u < p.unit_samples.size(); ++u) {
        p.unit_first[u].resize(p.unit_samples[u].size());
        for (size_t i = 0; i < p.unit_samples[u].size(); ++i, ++k) {
            p.unit_first[u][i] = chosen[static_cast<size_t>(k)];
            p.first_samples += chosen[static_cast<size_t>(k)];
        }
    }
}

AmbientChain install_ambient(rt::Renderer& ren, Plan* anchored, int spacing, bool timed) {
    AmbientChain chain;
    if (!anchored && !timed) return chain;
    ren.set_ambient(nullptr);
    std::unique_ptr<rt::Ambient> amb = rt::make_ambient(ren);
    if (anchored) {
        choose_anchors(*anchored, spacing);
        auto sa = std::make_unique<SparseAmbient>(ren, std::move(amb), anchored->width, anchored->height, spacing);
        chain.hook = sa.get();
        amb = std::move(sa);
    }
    if (timed) {
        auto ta = std::make_unique<TimedAmbient>(ren, std::move(amb));
        chain.timer = ta.get();
        amb = std::move(ta);
    }
    ren.set_ambient(std::move(amb));
    return chain;
}

} // namespace qsr
