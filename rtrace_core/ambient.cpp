// ambient.cpp: the indirect calculation. At -ab 0, for excluded surfaces and past the last bounce
// it is Radiance's "dumb ambient" (coef x -av, or the -aw log average). Otherwise Ward's irradiance
// cache (Ward, Rubinstein & Clear 1988) with gradients (Ward & Heckbert 1992), or with -aa 0 a
// stratified cosine-weighted hemisphere at every hit (Radiance's ambient.c and ambcomp.c).
#include "rtrace_core/ambient.h"

#include "rtrace_core/ambient_file.h"
#include "rtrace_core/ambient_hemi.h"
#include "rtrace_core/ambient_hessian.h"
#include "rtrace_core/ambient_strata.h"
#include "rtrace_core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>

namespace rt {
namespace {

constexpr double kAvgRefl = 0.5;        // Radiance's AVGREFL: assumed reflectance for ray weights
constexpr size_t kSyncEvery = 128;      // -af: records per append, about stock's BUFSIZ/AMBVALSIZ
constexpr size_t kMaxRecords = 1 << 20; // memory bound: 112 MB of records, 96 MB of nodes
constexpr int kMinDivCached = 7;        // at least 7 x 7 cells for a cached value
constexpr double kOutlier = 3;          // see the radius limit for outliers in sample_hemisphere()

// One hemisphere cell: sum of the radiances and inverse distances of its samples.
struct Cell {
    Color sum;
    double rinv = 0;
    int n = 0;
    Vec3 hit; // where its first sample hit, from the sample point (-aH's triangles)
};

void atomic_add(std::atomic<double>& a, double v) {
    double old = a.load(std::memory_order_relaxed);
    while (!a.compare_exchange_weak(old, old + v, std::memory_order_relaxed)) {
    }
}

std::string fmt_g(double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%g", v);
    return b;
}

// The chunk this thread works for (AmbientChunkScope), the records it has made so far, and the
// -aw sums it uses (computed once per chunk).
struct ChunkState {
    AmbientChunk c;
    bool on = false;
    uint32_t seq = 0;
    const void* aw_owner = nullptr;
    double aw_sum = 0;
    uint64_t aw_n = 0;
};
thread_local ChunkState t_chunk;

// Whether a chunk sees a record: its past cone (ambient.h), itself, earlier runs, and every
// record made outside chunks.
bool sees(const ChunkState& s, const AmbientRecord& r) {
    if (!s.on || r.wave < s.c.first_wave) return true;
    const uint32_t w = s.c.wave, k = s.c.index;
    if (r.wave >= w) return r.wave == w && r.chunk == k;
    const uint32_t dk = r.chunk > k ? r.chunk - k : k - r.chunk;
    return dk <= w - r.wave;
}

// Reading order of records: by chunk, then as the chunk made them.
bool made_before(const AmbientRecord& a, const AmbientRecord& b) {
    const uint64_t ka = chunk_key(a.wave, a.chunk), kb = chunk_key(b.wave, b.chunk);
    return ka != kb ? ka < kb : a.seq < b.seq;
}

// For each cell, the variance of its neighbours' brightness (large where an edge passes the
// cell), which -as super-sampling follows; etot gets their sum.
std::vector<double> neighbour_variance(const HemiLayout& lay, const std::vector<Cell>& cells,
                                       double& etot) {
    std::vector<double> e(cells.size(), 0.0);
    std::vector<double> b(cells.size());
    for (size_t i = 0; i < cells.size(); ++i)
        b[i] = bright(cells[i].sum);
    etot = 0;
    for (int i = 0; i < lay.cells(); ++i) {
        const int f = lay.nbr_first[i], l = lay.nbr_first[i + 1];
        if (l - f < 2) continue;
        double m = 0, m2 = 0;
        for (int k = f; k < l; ++k) {
            m += b[lay.nbr[k]];
            m2 += b[lay.nbr[k]] * b[lay.nbr[k]];
        }
        m /= (l - f);
        e[i] = std::max(0.0, m2 / (l - f) - m * m);
        etot += e[i];
    }
    return e;
}

// The squared excess of each cell's brightness b over its second brightest neighbour, summed:
// how uncertain a value carried by a few lucky cells is (see the radius in sample_hemisphere()).
double outlier_excess2(const HemiLayout& lay, const std::vector<double>& b) {
    double ex2 = 0;
    for (int i = 0; i < lay.cells(); ++i) {
        double m1 = 0, m2 = 0;
        for (int k = lay.nbr_first[i]; k < lay.nbr_first[i + 1]; ++k) {
            const double x = b[lay.nbr[k]];
            if (x > m1) {
                m2 = m1;
                m1 = x;
            } else if (x > m2) {
                m2 = x;
            }
        }
        if (b[i] > m2) ex2 += (b[i] - m2) * (b[i] - m2);
    }
    return ex2;
}

// -aH: the record's radii, axis and positional gradient from the irradiance Hessian of the
// triangles between the cells' first hits (Schwarzhaupt, Jensen & Jarosz 2012, as Radiance 6.1),
// with the cell brightnesses b made relative (0.99 b / mean + 0.01, so that a dark hemisphere
// still has the geometry's Hessian), then limited by nearby occluders. The rotational gradient
// stays the cells' (res.gdir). An outlier value (see sample_hemisphere()) keeps the -ar minimum.
void hessian_radii_of(HemisphereResult& res, const HemiLayout& lay, const std::vector<Cell>& cells,
                      const std::vector<double>& b, double bsum, const Vec3& n, const Vec3& u,
                      const Vec3& v, double wt, bool outlier, double minarad, double maxarad,
                      double aa) {
    const int nd = lay.n1, ncell = lay.cells();
    std::vector<Vec3> pts(static_cast<size_t>(ncell));
    std::vector<double> val(static_cast<size_t>(ncell));
    const bool lit = bsum > kFtiny;
    const double norm = lit ? 0.99 * ncell / bsum : 0;
    for (int i = 0; i < ncell; ++i) {
        pts[static_cast<size_t>(i)] = cells[static_cast<size_t>(i)].hit;
        val[static_cast<size_t>(i)] = lit ? b[static_cast<size_t>(i)] * norm + 0.01 : 1.0;
    }
    const IrradianceField f = triangle_field(nd, pts, val, n, u, v);
    const double sw = std::sqrt(wt);
    AnisoRadii ar;
    if (outlier) {
        ar.axis[0] = u;
        ar.axis[1] = v;
        ar.r[0] = ar.r[1] = std::min(minarad / sw, maxarad);
        const double g = std::hypot(f.g[0], f.g[1]) * minarad;
        ar.gpos[0] = g > 1 ? f.g[0] / g : f.g[0];
        ar.gpos[1] = g > 1 ? f.g[1] / g : f.g[1];
    } else {
        ar = hessian_radii(f, u, v, minarad, maxarad, wt, lit);
    }
    // The horizon: the square's border cells; overhead: the middle half of the cells.
    std::vector<Vec3> horizon;
    double rinv = 0;
    int nover = 0;
    for (int i = 0; i < ncell; ++i) {
        const int i1 = i / nd, i2 = i % nd;
        if (i1 == 0 || i2 == 0 || i1 == nd - 1 || i2 == nd - 1)
            horizon.push_back(cells[static_cast<size_t>(i)].hit);
        if (4 * i1 >= nd && 4 * i1 < 3 * nd && 4 * i2 >= nd && 4 * i2 < 3 * nd) {
            rinv += cells[static_cast<size_t>(i)].rinv;
            ++nover;
        }
    }
    const double overhead = rinv > kFtiny ? nover / rinv : kHuge;
    limit_by_occluders(ar, horizon, overhead, aa, minarad / sw);
    res.radius = ar.r[0];
    res.radius1 = ar.r[1];
    res.udir = ar.axis[0];
    if (lit) res.gpos = ar.axis[0] * ar.gpos[0] + ar.axis[1] * ar.gpos[1];
}

} // namespace

struct AmbientChunkScope::Saved {
    ChunkState prev;
};

AmbientChunkScope::AmbientChunkScope(const AmbientChunk& c) : saved_(new Saved{t_chunk}) {
    t_chunk = ChunkState();
    t_chunk.c = c;
    t_chunk.on = c.wave > 0;
}

AmbientChunkScope::~AmbientChunkScope() {
    t_chunk = saved_->prev;
    delete saved_;
}

Ambient::Ambient(const Renderer& r) : ren_(r) {}
Ambient::~Ambient() = default;

Color Ambient::multambient(Ray& r, const Vec3& normal, const Color& coef) {
    return coef * ren_.options().av;
}

std::unique_ptr<Ambient> make_ambient(const Renderer& r) {
    if (r.options().ab <= 0) return std::make_unique<Ambient>(r);
    return std::make_unique<IrradianceCache>(r);
}

std::string IrradianceCache::options_string(const RenderOptions& o) {
    std::string s = "-av " + fmt_g(o.av.r) + " " + fmt_g(o.av.g) + " " + fmt_g(o.av.b) + " -aw " +
                    std::to_string(o.aw) + " -ab " + std::to_string(o.ab) + " -aa " + fmt_g(o.aa) +
                    " -ad " + std::to_string(o.ad) + " -as " + std::to_string(o.as) + " -ar " +
                    std::to_string(o.ar) + " -dr " + std::to_string(o.dr) + " -ds " + fmt_g(o.ds) +
                    " -dt " + fmt_g(o.dt) + " -dc " + fmt_g(o.dc) + " -dj " + fmt_g(o.dj) +
                    " -ss " + fmt_g(o.ss) + " -st " + fmt_g(o.st) + " -lr " + std::to_string(o.lr) +
                    " -lw " + fmt_g(o.lw) + (o.backvis ? " -bv+" : " -bv-") +
                    (o.ah ? " -aH+" : " -aH-");
    for (auto& m : o.ae)
        s += " -ae " + m;
    for (auto& m : o.ai)
        s += " -ai " + m;
    return s;
}

IrradianceCache::IrradianceCache(const Renderer& r) : Ambient(r), opt_(r.options()) {
    const Scene& sc = r.scene();
    // Radiance's setambres(): -ar sets the smallest radius, the largest is 64 times that.
    const double cs = sc.cube_size > 0 ? sc.cube_size : 1.0;
    if (opt_.ar <= 0) {
        minarad_ = 0;
        maxarad_ = 0.2 * cs;
    } else {
        minarad_ = cs / opt_.ar;
        maxarad_ = std::min(64 * minarad_, 0.2 * cs);
    }
    if (minarad_ <= kFtiny) minarad_ = 10 * kFtiny;
    if (maxarad_ <= minarad_) maxarad_ = 64 * minarad_;

    // -ae/-ai: by material (modifier) name.
    ambient_on_.assign(sc.materials.size(), 1);
    if (!opt_.ae.empty() || !opt_.ai.empty()) {
        const bool include = !opt_.ai.empty();
        const auto& names = include ? opt_.ai : opt_.ae;
        for (auto& m : sc.materials) {
            bool listed = std::find(names.begin(), names.end(), m->name) != names.end();
            ambient_on_[m->index] = listed == include;
        }
    }
    if (opt_.aa > kFtiny)
        cache_ = std::make_unique<AmbientCache>(sc.cube_min, cs, opt_.aa, kMaxRecords,
                                                std::min(opt_.ab, 256));

    if (!opt_.af.empty()) {
        if (!cache_) {
            warnings_.push_back("zero ambient accuracy so \"" + opt_.af + "\" not opened");
        } else {
            std::string cmd = "qsrpict " + options_string(opt_);
            for (auto& f : sc.files)
                cmd += " " + f;
            char cube[160];
            std::snprintf(cube, sizeof(cube), "%.9g %.9g %.9g %.9g", sc.cube_min.x, sc.cube_min.y,
                          sc.cube_min.z, cs);
            file_ = std::make_unique<AmbientFile>(opt_.af, cmd, options_string(opt_), cube);
            for (AmbientRecord rec : file_->take_loaded()) {
                rec.seq = seq0_.fetch_add(1, std::memory_order_relaxed);
                store(rec, true);
            }
            n_loaded_ = cache_->size();
            if (file_->read_only())
                warnings_.push_back("loaded " + std::to_string(n_loaded_.load()) +
                                    " values from read-only ambient file \"" + opt_.af + "\"");
            if (file_->bad_records())
                warnings_.push_back("ambient file \"" + opt_.af +
                                    "\": " + std::to_string(file_->bad_records()) +
                                    " corrupted records ignored");
        }
    }
}

IrradianceCache::~IrradianceCache() {
    try {
        finish();
    } catch (...) {
        // finish() is called by the tool, which reports its errors; nothing to report from here.
    }
}

size_t IrradianceCache::records() const {
    return cache_ ? cache_->size() : 0;
}

void IrradianceCache::finish() {
    if (finished_ || !file_) return;
    finished_ = true;
    sync_file(true);
}

std::string IrradianceCache::report() const {
    char b[512];
    const uint64_t lk = n_lookup_.load(), hit = n_hit_.load();
    if (!cache_) {
        std::snprintf(b, sizeof(b),
                      "ambient: no cache (-aa 0), %llu hemispheres, %llu ambient rays",
                      (unsigned long long)n_hemi_.load(), (unsigned long long)n_rays_.load());
        return b;
    }
    std::snprintf(
        b, sizeof(b),
        "ambient: %zu records (%llu made here, %llu from file, %llu shared by other processes), "
        "%llu lookups, %.1f%% from the cache, %llu ambient rays, %.1f MB of %zu-record limit%s",
        cache_->size(), (unsigned long long)n_made_.load(), (unsigned long long)n_loaded_.load(),
        (unsigned long long)n_shared_.load(), (unsigned long long)lk, lk ? 100.0 * hit / lk : 0.0,
        (unsigned long long)n_rays_.load(), cache_->bytes() / 1048576.0, cache_->capacity(),
        n_unstored_.load()
            ? (", " + std::to_string(n_unstored_.load()) + " values not stored").c_str()
            : "");
    return b;
}

Color IrradianceCache::dumb(const Color& coef) const {
    if (opt_.aw <= 0) return coef * opt_.av;
    uint64_t n = navsum_.load(std::memory_order_relaxed);
    double sum = avsum_.load(std::memory_order_relaxed);
    ChunkState& cs = t_chunk;
    if (cs.on) {
        if (cs.aw_owner != this) {
            cs.aw_owner = this;
            const auto s = aw_sums(cs.c);
            cs.aw_sum = s.first;
            cs.aw_n = s.second;
        }
        sum += cs.aw_sum;
        n += cs.aw_n;
    }
    if (n == 0) return coef * opt_.av;
    const double l = bright(opt_.av);
    if (l > kFtiny) {
        double d = std::exp((std::log(l) * opt_.aw + sum) / (opt_.aw + static_cast<double>(n))) / l;
        return coef * opt_.av * d;
    }
    return coef * std::exp(sum / static_cast<double>(n));
}

Color IrradianceCache::multambient(Ray& r, const Vec3& normal, const Color& coef) {
    if (opt_.ad <= 0 || r.amb_level >= opt_.ab) return dumb(coef);
    if (r.hit.surf >= 0) {
        const Material* m = hit_material(ren_.scene(), r.hit);
        if (m && !ambient_on_[m->index]) return dumb(coef);
    }
    if (!cache_) { // -aa 0: a fresh hemisphere every time
        HemisphereResult h = sample_hemisphere(r, normal, coef, r.weight, false);
        return h.ok ? h.value : dumb(coef);
    }
    n_lookup_.add();
    Color v;
    double w = lookup(r, normal, v);
    if (w > kFtiny) {
        n_hit_.add();
        return coef * (v * (1.0 / w));
    }
    if (make_record(r, normal, v)) return coef * v;
    return dumb(coef);
}

double IrradianceCache::lookup(const Ray& r, const Vec3& n, Color& value) const {
    // Radiance's sumambient(): level and weight, angle, behind, distance tests; the value
    // extrapolated with both gradients and weighted by a product of hat functions. Unlike stock,
    // only records of the same bounce level are used: stock also takes records from fewer
    // bounces up, which adds bounces beyond -ab (+14% at -ab 8 in a furnace of albedo 0.9).
    const double aa = opt_.aa;
    double maxangle = 10.0 * kPi / 180.0 + aa;
    if (r.weight < 0.6) maxangle = (maxangle - kPi / 2) * std::pow(r.weight, 0.13) + kPi / 2;
    const double maxangle2 = maxangle * maxangle;
    const double behind = -minarad_ * aa - 0.001;
    const int lvl = std::min(r.amb_level, 255);
    const Vec3 p = r.hit.point;
    double wsum = 0;
    Color acc;
    // In a chunk, what it sees is added up in reading order (the octree's order is the order of
    // inserts, which depends on timing). Few records reach a point: sorting them costs nothing.
    const ChunkState& cs = t_chunk;
    struct Term {
        const AmbientRecord* rec;
        double fw, w;
    };
    constexpr int kSmall = 32;
    Term small[kSmall];
    std::vector<Term> big;
    int nsmall = 0;
    cache_->visit(p, lvl, [&](const AmbientRecord& rec) {
        if (rec.level != lvl || rec.weight < 0.9 * r.weight || !sees(cs, rec)) return;
        const Vec3 rn = rec.n();
        const double d = dot(rn, n);
        if (d <= 0) return;
        const double dr2 =
            std::max(0.0, 2 - 2 * d); // about the angle squared (d may exceed 1 in floats)
        if (dr2 >= maxangle2) return;
        const Vec3 dp = p - rec.p();
        const double dn = dot(dp, rn);
        if (dn < behind) return;
        double dt2;
        if (rec.radius1 > 0) { // -aH: the ellipse, and off the surface the smaller radius
            const Vec3 ud = rec.ud();
            const double du = dot(dp, ud), dw = dot(dp, cross(rn, ud));
            const double r0 = rec.radius, r1 = rec.radius1, rn2 = std::min(r0, r1);
            dt2 = dn * dn / (rn2 * rn2) + du * du / (r0 * r0) + dw * dw / (r1 * r1);
        } else {
            const double inv_r = 1.0 / rec.radius;
            dt2 = dot(dp, dp) * inv_r * inv_r;
        }
        if (dt2 >= aa * aa) return;
        double f = 1 + dot(rec.gp(), dp) + dot(rec.gd(), cross(rn, n));
        if (f < 0.05) return; // extrapolated too far to trust
        if (f > 20) f = 20;
        const double w = (1 - std::sqrt(dr2) / maxangle) * (1 - std::sqrt(dt2) / aa);
        if (!cs.on) {
            acc += rec.val() * (f * w);
            wsum += w;
        } else if (big.empty() && nsmall < kSmall) {
            small[nsmall++] = Term{&rec, f * w, w};
        } else {
            if (big.empty()) big.assign(small, small + nsmall);
            big.push_back(Term{&rec, f * w, w});
        }
    });
    if (cs.on) {
        Term* t = big.empty() ? small : big.data();
        const size_t count = big.empty() ? static_cast<size_t>(nsmall) : big.size();
        for (size_t i = 1; i < count; ++i) // insertion sort: stable, and there are few
            for (size_t j = i; j > 0 && made_before(*t[j].rec, *t[j - 1].rec); --j)
                std::swap(t[j], t[j - 1]);
        for (size_t i = 0; i < count; ++i) {
            acc += t[i].rec->val() * t[i].fw;
            wsum += t[i].w;
        }
    }
    value = acc;
    return wsum;
}

HemisphereResult IrradianceCache::sample_hemisphere(Ray& r, const Vec3& n, const Color& coef,
                                                    double wt, bool cached) const {
    HemisphereResult res;
    const int ad = opt_.ad;
    if (!cached && opt_.lw > 0) { // Radiance's inithemi(): keep -aa 0 rays above -lw
        double d = 0.8 * intens(coef) * r.weight / (ad * opt_.lw);
        if (wt > d) wt = d;
    }
    const double want = ad * wt; // cells wanted
    // n x n cells of Shirley & Chiu's square-to-disk map, as stock 6.1 (n = sqrt(ad * weight)).
    const int nd = std::max(static_cast<int>(std::sqrt(want) + 0.5), cached ? kMinDivCached : 1);
    const HemiLayout& lay = HemiLayout::get(HemiLayout::Square, nd, nd);
    const int ncell = lay.cells();
    res.cells = ncell;
    const Vec3 u = perpendicular(n), v = cross(n, u);
    // A cached value's rays carry weight 0.5 (AVGREFL); -aa 0's carry their true coefficient.
    const Color rc = cached ? Color(kAvgRefl) : coef * (1.0 / ncell);
    const double rci = intens(rc);
    std::vector<Cell> cells(static_cast<size_t>(ncell));
    Rng& rng = *r.rng;
    const double far = 10 * ren_.scene().cube_size + 1000;
    // Each sample's place in its cell: uniform there, but spread across the cells of this
    // hemisphere by its key (ambient_strata.h), which leaves less noise than independent jitter.
    const uint32_t key = static_cast<uint32_t>(rng.next_u64() >> 33);
    auto sample = [&](int i) -> bool {
        Ray ar;
        if (!ren_.spawn(ar, r, kAmbientRay, rc)) return false;
        ar.amb_level = r.amb_level + 1;
        double ja, jb;
        strata_offset(key, i, cells[static_cast<size_t>(i)].n, rng, ja, jb);
        const Vec3 d = lay.direction(i, ja, jb);
        ar.dir = normalized(u * d.x + v * d.y + n * d.z);
        ren_.trace(ar);
        ++res.rays;
        Color l = ar.col;
        // Russian roulette (-lr <= 0) may have raised the coefficient of a surviving ray.
        if (rci > 0) {
            double boost = intens(ar.coef) / rci;
            if (boost > 1.000001) l *= boost;
        }
        for (int c = 0; c < 3; ++c)
            if (!(l[c] >= 0) || !std::isfinite(l[c])) l[c] = 0;
        Cell& cl = cells[static_cast<size_t>(i)];
        if (cl.n == 0) // as stock, a miss counts as a hit at 10 cube sizes + 1000
            cl.hit = ar.dir * ((ar.t > kFtiny && ar.t < far) ? ar.t : far);
        cl.sum += l;
        if (ar.t > kFtiny && ar.t < kHuge) cl.rinv += 1.0 / ar.t;
        ++cl.n;
        return true;
    };
    int ok = 0;
    for (int i = 0; i < ncell; ++i)
        ok += sample(i);
    n_hemi_.fetch_add(1, std::memory_order_relaxed);
    if (ok == 0) {
        n_rays_.fetch_add(static_cast<uint64_t>(res.rays), std::memory_order_relaxed);
        return res;
    }
    res.ok = true;
    res.complete = ok == ncell;
    double rsum = 0;
    for (auto& c : cells)
        rsum += c.rinv;
    // Super-sampling (-as): extra rays for the cells whose neighbours differ most, in proportion
    // (as Radiance 6.1's ambsupersamp()). A cell's own first sample is left out of its estimate,
    // so that choosing it does not depend on its own value: the cell means stay unbiased.
    int ns = static_cast<int>(opt_.as * wt + 0.5);
    const bool close = rsum > kFtiny && ncell / rsum < minarad_;
    if (res.complete && ncell >= 49 && ns >= 4 * std::sqrt(static_cast<double>(ncell)) && !close) {
        double etot = 0;
        const std::vector<double> e = neighbour_variance(lay, cells, etot);
        for (int i = 0; i < ncell && ns > 0 && etot > kFtiny * kFtiny; ++i) {
            int nss = static_cast<int>(e[i] / etot * ns + rng.next());
            for (int k = 0; k < nss && ns > 0; ++k, --ns)
                sample(i);
            etot -= e[i];
        }
    }
    // Cell means: the value, the inverse distances, and what the gradients need.
    Color sum;
    rsum = 0;
    std::vector<double> b(cells.size()), rinv(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) {
        Cell& c = cells[i];
        if (c.n > 1) {
            c.sum *= 1.0 / c.n;
            c.rinv /= c.n;
        }
        sum += c.sum;
        rsum += c.rinv;
        b[i] = bright(c.sum);
        rinv[i] = c.rinv;
    }
    res.value = sum * (1.0 / ncell);
    if (!cached) res.value *= coef;
    n_rays_.fetch_add(static_cast<uint64_t>(res.rays), std::memory_order_relaxed);
    if (!cached) return res;

    // Gradients (Ward & Heckbert 1992) over the value. Irradiance E = pi x mean radiance, and a
    // boundary's weight is already in disk-area units, so both sums are divided by sum L / N x ...
    const double bsum = bright(sum);
    if (res.complete && bsum > kFtiny) {
        double tx = 0, ty = 0, rx = 0, ry = 0;
        for (const auto& e : lay.edges) {
            const double k = (b[e.b] - b[e.a]) * std::max(rinv[e.a], rinv[e.b]);
            tx += k * e.gx;
            ty += k * e.gy;
        }
        for (int i = 0; i < ncell; ++i) {
            rx += b[i] * lay.rotx[i];
            ry += b[i] * lay.roty[i];
        }
        // E = (pi / N) sum L over cells; the boundary sum is dE directly (disk units).
        const double e0 = kPi * bsum / ncell;
        res.gpos = (u * tx + v * ty) * (1.0 / e0);
        res.gdir = (u * rx + v * ry) * (1.0 / bsum);
    }
    // Radius: harmonic mean distance, shrunk where the gradient is steep, within -ar's limits.
    double arad = rsum > kFtiny ? ncell / rsum : maxarad_;
    const bool outlier =
        bsum > kFtiny && std::sqrt(outlier_excess2(lay, b)) > kOutlier * opt_.aa * bsum;
    if (opt_.ah && res.complete) {
        hessian_radii_of(res, lay, cells, b, bsum, n, u, v, wt, outlier, minarad_, maxarad_,
                         opt_.aa);
        return res;
    }
    // A value carried by one or two cells much brighter than their neighbours (a small bright
    // thing that a sample found by chance: the cell's true mean could be anything from 0 to what
    // it got) is uncertain by about their excess over their second brightest neighbour (a cell on
    // the edge of a bright patch, or on a bright line, has two bright neighbours). The gradient
    // misses this (the boundaries of one bright cell cancel). A value uncertain by more than
    // kOutlier x aa keeps only the -ar minimum radius, so its blotch is no larger than the cache's
    // spacing. (Only the lucky records shrink, which darkens the mean a little; the factor keeps
    // that to real outliers: 1 costs the indirect scene 1.5% of its -ab 2 mean, 3 nothing.)
    if (outlier) arad = minarad_;
    const double g2 = length2(res.gpos);
    if (g2 * arad * arad > 1) arad = 1 / std::sqrt(g2);
    if (arad < minarad_) {
        arad = minarad_;
        if (g2 * arad * arad > 1) res.gpos *= 1 / (arad * std::sqrt(g2)); // cap the gradient
    }
    arad /= std::sqrt(wt);
    res.radius = std::min(arad, maxarad_);
    return res;
}

bool IrradianceCache::make_record(Ray& r, const Vec3& n, Color& value) {
    const int al = r.amb_level;
    double wt = std::pow(kAvgRefl, al);
    if (r.weight < 0.1 * wt) wt = 1.25 * r.weight; // Radiance's heuristic override
    HemisphereResult h = sample_hemisphere(r, n, Color(1, 1, 1), wt, true);
    if (!h.ok) return false;
    value = h.value;
    if (!h.complete || h.radius <= kFtiny) return true; // usable here, not worth keeping
    AmbientRecord rec;
    for (int i = 0; i < 3; ++i) {
        rec.pos[i] = static_cast<float>(r.hit.point[i]);
        rec.normal[i] = static_cast<float>(n[i]);
        rec.gpos[i] = static_cast<float>(h.gpos[i]);
        rec.gdir[i] = static_cast<float>(h.gdir[i]);
        rec.value[i] = static_cast<float>(h.value[i]);
    }
    rec.radius = static_cast<float>(h.radius);
    if (h.radius1 > 0) {
        rec.radius1 = static_cast<float>(h.radius1);
        for (int i = 0; i < 3; ++i)
            rec.udir[i] = static_cast<float>(h.udir[i]);
    }
    rec.weight = static_cast<float>(wt);
    rec.level = static_cast<uint8_t>(std::min(al, 255));
    if (!rec.valid()) return true;
    ChunkState& cs = t_chunk;
    if (cs.on) {
        rec.wave = cs.c.wave;
        rec.chunk = cs.c.index;
        rec.seq = cs.seq++;
    } else {
        rec.seq = seq0_.fetch_add(1, std::memory_order_relaxed);
    }
    n_made_.fetch_add(1, std::memory_order_relaxed);
    store(rec, false);
    return true;
}

void IrradianceCache::store(const AmbientRecord& rec, bool from_file) {
    if (!cache_->insert(rec)) {
        n_unstored_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    const double b = bright(rec.val());
    if (b > kFtiny && opt_.aw > 0) { // -aw's log average
        if (rec.wave == 0) {
            atomic_add(avsum_, std::log(b));
            navsum_.fetch_add(1, std::memory_order_relaxed);
        } else {
            std::lock_guard<std::mutex> lk(aw_mu_);
            if (aw_wave_.size() <= rec.wave) aw_wave_.resize(rec.wave + 1);
            aw_wave_[rec.wave].push_back({chunk_key(rec.wave, rec.chunk), rec.seq, std::log(b)});
        }
    }
    if (from_file || !file_ || file_->read_only()) return;
    bool due;
    {
        std::lock_guard<std::mutex> lk(pend_mu_);
        pending_.push_back(rec);
        due = pending_.size() >= pending_kept_ + kSyncEvery;
    }
    if (due) sync_file(false);
}

std::pair<double, uint64_t> IrradianceCache::aw_sums(const AmbientChunk& c) const {
    // The waves whose every chunk is in c's cone: its chunks (w - j, k - j..k + j) cover a whole
    // wave once j reaches per_wave - 1 (and j = 1 at least: c's own wave is not done).
    // Earlier runs are done.
    const uint32_t lag = std::max<uint32_t>(1, c.per_wave - 1);
    const uint32_t last = std::max(c.wave > lag ? c.wave - lag : 0, c.first_wave - 1);
    if (last == 0) return {0.0, 0};
    std::lock_guard<std::mutex> lk(aw_mu_);
    if (aw_sum_.empty()) aw_sum_.push_back({0.0, 0}); // wave 0: in avsum_
    while (aw_sum_.size() <= last) {
        const size_t v = aw_sum_.size();
        std::pair<double, uint64_t> s = aw_sum_.back();
        if (v < aw_wave_.size()) {
            std::vector<LogValue>& vals = aw_wave_[v];
            std::sort(vals.begin(), vals.end(), [](const LogValue& a, const LogValue& b) {
                return a.key != b.key ? a.key < b.key : a.seq < b.seq;
            });
            for (const LogValue& l : vals) {
                s.first += l.log;
                ++s.second;
            }
            std::vector<LogValue>().swap(vals);
        }
        aw_sum_.push_back(s);
    }
    return aw_sum_[last];
}

void IrradianceCache::sync_file(bool wait) {
    std::unique_lock<std::mutex> lk(sync_mu_, std::defer_lock);
    if (wait)
        lk.lock();
    else if (!lk.try_lock())
        return; // another thread is writing; ours go with the next batch
    // The file holds the records in reading order: an append takes those of the chunks that are
    // all done (every later record comes from a later chunk), sorted; at the end, all of them.
    std::vector<AmbientRecord> mine;
    {
        std::lock_guard<std::mutex> pl(pend_mu_);
        const ChunkState& cs = t_chunk;
        if (wait || !cs.on || !cs.c.done_before) {
            mine.swap(pending_);
        } else {
            const uint64_t done = cs.c.done_before->load(std::memory_order_acquire);
            std::vector<AmbientRecord> keep;
            for (const AmbientRecord& rec : pending_)
                (rec.wave == 0 || chunk_key(rec.wave, rec.chunk) < done ? mine : keep).push_back(rec);
            pending_.swap(keep);
        }
        pending_kept_ = pending_.size();
    }
    std::sort(mine.begin(), mine.end(), made_before);
    for (AmbientRecord rec : file_->sync(mine)) {
        rec.seq = seq0_.fetch_add(1, std::memory_order_relaxed);
        store(rec, true);
        n_shared_.fetch_add(1, std::memory_order_relaxed);
    }
}

} // namespace rt
