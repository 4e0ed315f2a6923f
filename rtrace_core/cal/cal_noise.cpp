// cal_noise.cpp: Perlin's improved noise, Radiance's fractal lattice noise and its rand().
#include "rtrace_core/cal/cal_noise.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
#include <immintrin.h>
#endif

namespace rt::cal {

namespace {

// Ken Perlin's permutation of 0..255 from his reference implementation of improved noise.
constexpr unsigned char kPerm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103,
    30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,
    197, 62,  94,  252, 219, 203, 117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174,
    20,  125, 136, 171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158, 231,
    83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,  55,  46,  245, 40,  244, 102, 143,
    54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,  18,  169, 200, 196,
    135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124,
    123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,
    182, 189, 28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101,
    155, 167, 43,  172, 9,   129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185,
    112, 104, 218, 246, 97,  228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,
    51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157, 184, 84,  204, 176,
    115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114, 67,  29,  24,  72,  243,
    141, 128, 195, 78,  66,  215, 61,  156, 180};

inline int perm(int i) {
    return kPerm[i & 0xff];
}

// Quintic fade 6t^5 - 15t^4 + 10t^3, in the nesting Perlin gives it.
inline double fade(double t) {
    return t * t * t * (t * (t * 6. - 15.) + 10.);
}
inline double mix(double t, double a, double b) {
    return a + t * (b - a);
}

// Dot product of (x,y,z) with one of the 12 edge directions picked by the low 4 bits: Perlin's
// u +- v, u and v chosen among x, y, z by the hash. Tabled (which coordinates, which signs) so
// that no branch depends on the hash; a product by +-1 is exact, signed zeros included, so the
// values are those of the choices written out.
struct GradientTerm {
    unsigned char u, v; // coordinate indices
    double su, sv;      // signs
};
constexpr GradientTerm kGradient[16] = {
    {0, 1, 1, 1},  {0, 1, -1, 1},  {0, 1, 1, -1},  {0, 1, -1, -1}, {0, 2, 1, 1},  {0, 2, -1, 1},
    {0, 2, 1, -1}, {0, 2, -1, -1}, {1, 2, 1, 1},   {1, 2, -1, 1},  {1, 2, 1, -1}, {1, 2, -1, -1},
    {1, 0, 1, 1},  {1, 2, -1, 1},  {1, 0, 1, -1},  {1, 2, -1, -1}};
inline double gradient(int hash, double x, double y, double z) {
    const GradientTerm& g = kGradient[hash & 15];
    const double c[3] = {x, y, z};
    return g.su * c[g.u] + g.sv * c[g.v];
}

constexpr double kStep = .0005; // Radiance's noise EPSILON: difference step and fractal unit

// Beyond this magnitude (or for NaN) the lattice index would not fit an integer; stock's
// result there is undefined; ours is 0 for fnoise3, and noise3 uses its period of 256 beyond 1e9.
constexpr double kHuge = 1e15;

double wrap256(double x) {
    return std::fabs(x) < 1e9 ? x : std::fmod(x, 256.0);
}

} // namespace

namespace {

// The unit cube holding a point (its lower corner, before the period of 256 is taken) and the
// hashes of its corners, in the order the blend takes them.
struct PerlinCell {
    int floor[3];
    int hash[8];
};

inline int floor_int(double x) {
    return static_cast<int>(x) - (x < 0);
}

inline void perlin_cell(int fx, int fy, int fz, PerlinCell& c) {
    c.floor[0] = fx, c.floor[1] = fy, c.floor[2] = fz;
    const int ix = fx & 0xff, iy = fy & 0xff, iz = fz & 0xff;
    const int a = perm(ix) + iy, aa = perm(a) + iz, ab = perm(a + 1) + iz;
    const int b = perm(ix + 1) + iy, ba = perm(b) + iz, bb = perm(b + 1) + iz;
    c.hash[0] = perm(aa), c.hash[1] = perm(ba), c.hash[2] = perm(ab), c.hash[3] = perm(bb);
    c.hash[4] = perm(aa + 1), c.hash[5] = perm(ba + 1), c.hash[6] = perm(ab + 1);
    c.hash[7] = perm(bb + 1);
}

// The corners' gradients at the point's place (x, y, z) in the cube, blended by the fades.
[[gnu::always_inline]] inline double perlin_blend(const int (&h)[8], const double (&p)[3],
                                                const double (&f)[3]) {
    const double x = p[0], y = p[1], z = p[2], u = f[0], v = f[1], w = f[2];
    const double near_z = mix(v, mix(u, gradient(h[0], x, y, z), gradient(h[1], x - 1, y, z)),
                              mix(u, gradient(h[2], x, y - 1, z), gradient(h[3], x - 1, y - 1, z)));
    const double far_z =
        mix(v, mix(u, gradient(h[4], x, y, z - 1), gradient(h[5], x - 1, y, z - 1)),
            mix(u, gradient(h[6], x, y - 1, z - 1), gradient(h[7], x - 1, y - 1, z - 1)));
    return mix(w, near_z, far_z);
}

// Noise at a finite point already within the period's range: its cell, place and fades too.
[[gnu::always_inline]] inline double perlin_at(double x, double y, double z, PerlinCell& cell,
                                             double (&place)[3], double (&fades)[3]) {
    perlin_cell(floor_int(x), floor_int(y), floor_int(z), cell);
    place[0] = x - cell.floor[0], place[1] = y - cell.floor[1], place[2] = z - cell.floor[2];
    for (int i = 0; i < 3; ++i)
        fades[i] = fade(place[i]);
    return perlin_blend(cell.hash, place, fades);
}

} // namespace

double perlin_noise(double x, double y, double z) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return 0;
    PerlinCell cell;
    double place[3], fades[3];
    return perlin_at(wrap256(x), wrap256(y), wrap256(z), cell, place, fades);
}

namespace {

// Four points' noise in one cube, lane by lane the arithmetic of perlin_blend (a product by
// +-1 exact, no fused operations), as a vector of four: the point and its three steps back.
typedef double Lanes __attribute__((vector_size(32)));
// The helpers below are always inlined: no call passes a vector, so GCC's note that such a
// call's ABI depends on AVX does not apply (GCC gives it at the end of the file, hence for the
// whole file).
#pragma GCC diagnostic ignored "-Wpsabi"

[[gnu::always_inline]] inline Lanes gradient4(int hash, const Lanes (&c)[3]) {
    const GradientTerm& g = kGradient[hash & 15];
    return g.su * c[g.u] + g.sv * c[g.v];
}
[[gnu::always_inline]] inline Lanes mix4(const Lanes& t, const Lanes& a, const Lanes& b) {
    return a + t * (b - a);
}
[[gnu::always_inline]] inline void blend4(const int (&h)[8], const Lanes (&p)[3],
                                          const Lanes (&f)[3], Lanes& out) {
    const Lanes x = p[0], y = p[1], z = p[2], x1 = x - 1, y1 = y - 1, z1 = z - 1;
    const Lanes c0[3] = {x, y, z}, c1[3] = {x1, y, z}, c2[3] = {x, y1, z}, c3[3] = {x1, y1, z};
    const Lanes c4[3] = {x, y, z1}, c5[3] = {x1, y, z1}, c6[3] = {x, y1, z1};
    const Lanes c7[3] = {x1, y1, z1};
    const Lanes near_z = mix4(f[1], mix4(f[0], gradient4(h[0], c0), gradient4(h[1], c1)),
                              mix4(f[0], gradient4(h[2], c2), gradient4(h[3], c3)));
    const Lanes far_z = mix4(f[1], mix4(f[0], gradient4(h[4], c4), gradient4(h[5], c5)),
                             mix4(f[0], gradient4(h[6], c6), gradient4(h[7], c7)));
    out = mix4(f[2], near_z, far_z);
}
// Plain arrays across the calls (a vector there would change the ABI with the target).
using LaneArray = double[3][4];
// The fades too, lane by lane fade()'s operations.
[[gnu::always_inline]] inline void blend4_arrays(const int (&h)[8], const LaneArray& p,
                                                 double (&out)[4]) {
    Lanes lp[3], lf[3];
    for (int i = 0; i < 3; ++i) {
        std::memcpy(&lp[i], p[i], sizeof(Lanes));
        const Lanes t = lp[i];
        lf[i] = t * t * t * (t * (t * 6. - 15.) + 10.);
    }
    Lanes v;
    blend4(h, lp, lf, v);
    std::memcpy(out, &v, sizeof v);
}
[[gnu::noinline]] void blend4_plain(const int (&h)[8], const LaneArray& p, double (&out)[4]) {
    blend4_arrays(h, p, out);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
const bool kBlendAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
#endif

// The last point's slopes, per thread: a texture asks noise3x, noise3y and noise3z at one
// point (stock keeps the point's noise for the same reason). All three are computed at the
// first: each is the difference of the noise at the point and a step back along its axis,
// points that almost always lie in the point's cube, so the four values share its hashes and
// are blended together, one lane each.
struct NoiseMemo {
    double x = std::nan(""), y = 0, z = 0;
    double slope[3] = {0, 0, 0};
};
thread_local NoiseMemo t_memo;

// Avx2: built for AVX2 (as fractal_cell_as), with the blend inline.
template <bool Avx2>
[[gnu::always_inline]] inline void compute_slopes_as(NoiseMemo& m) {
    const double p[3] = {m.x, m.y, m.z};
    // Within the period's plain range (wrap256 keeps the point; false for NaN).
    const bool direct =
        std::fabs(p[0]) < 1e9 && std::fabs(p[1]) < 1e9 && std::fabs(p[2]) < 1e9;
    if (!direct) { // beyond it (or not finite): each point on its own
        const double value = perlin_noise(p[0], p[1], p[2]);
        for (int axis = 0; axis < 3; ++axis) {
            double q[3] = {p[0], p[1], p[2]};
            q[axis] -= kStep;
            m.slope[axis] = (value - perlin_noise(q[0], q[1], q[2])) / kStep;
        }
        return;
    }
    PerlinCell cell;
    perlin_cell(floor_int(p[0]), floor_int(p[1]), floor_int(p[2]), cell);
    // Lane 0 the point's place in the cube, lane 1 + i its step back along axis i.
    double place[3], back[3];
    bool inside[3]; // the step back stays in the cube (and in the plain range)
    for (int i = 0; i < 3; ++i) {
        place[i] = p[i] - cell.floor[i];
        const double q = p[i] - kStep;
        inside[i] = std::fabs(q) < 1e9 && floor_int(q) == cell.floor[i];
        back[i] = q - cell.floor[i];
    }
    double v[4];
    if constexpr (Avx2) {
        // The lanes built in registers: through an array, two 16-byte stores read back as one
        // 32-byte load, which the processor cannot forward from the stores (it waits for them).
        // Each lane named (a lane set by a variable index goes through memory too).
        const Lanes lp[3] = {{place[0], back[0], place[0], place[0]},
                             {place[1], place[1], back[1], place[1]},
                             {place[2], place[2], place[2], back[2]}};
        Lanes lf[3];
        for (int i = 0; i < 3; ++i) {
            const Lanes t = lp[i];
            lf[i] = t * t * t * (t * (t * 6. - 15.) + 10.); // fade(), lane by lane
        }
        Lanes out;
        blend4(cell.hash, lp, lf, out);
        for (int l = 0; l < 4; ++l)
            v[l] = out[l];
    } else {
        LaneArray lp;
        for (int i = 0; i < 3; ++i) {
            for (int l = 0; l < 4; ++l)
                lp[i][l] = place[i];
            lp[i][1 + i] = back[i];
        }
        blend4_plain(cell.hash, lp, v);
    }
    for (int axis = 0; axis < 3; ++axis) {
        double b = v[1 + axis];
        if (!inside[axis]) {
            double q[3] = {p[0], p[1], p[2]};
            q[axis] -= kStep;
            b = perlin_noise(q[0], q[1], q[2]);
        }
        m.slope[axis] = (v[0] - b) / kStep;
    }
}

void compute_slopes_plain(NoiseMemo& m) {
    compute_slopes_as<false>(m);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
__attribute__((target("avx2"))) void compute_slopes_avx2(NoiseMemo& m) {
    compute_slopes_as<true>(m);
}
#endif
void compute_slopes(NoiseMemo& m) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
    if (kBlendAvx2) return compute_slopes_avx2(m);
#endif
    compute_slopes_plain(m);
}

} // namespace

double perlin_noise_slope(double x, double y, double z, int axis) {
    NoiseMemo& m = t_memo;
    if (!(x == m.x && y == m.y && z == m.z)) {
        m.x = x, m.y = y, m.z = z;
        compute_slopes(m);
    }
    return m.slope[axis];
}

namespace {

// Radiance's lattice hash of a seed 17x+23y+29z. Only the low 31 bits of stock's 64-bit
// arithmetic reach the result, and shifts, products and sums carry no high bits down, so
// 32-bit arithmetic gives the same values. 2^-30 is exact, as stock's division by 2^30 is.
inline double seed_random(std::uint32_t s) {
    s ^= s << 13;
    const std::uint32_t h = (s * (s * s * 15731u + 789221u) + 1376312589u) & 0x7fffffffu;
    return 1.0 - static_cast<double>(static_cast<std::int32_t>(h)) * 0x1p-30;
}

// The four corners (ascending, the order stock sums them in) whose bit i is b.
constexpr int kFace[3][2][4] = {{{0, 2, 4, 6}, {1, 3, 5, 7}},
                                {{0, 1, 4, 5}, {2, 3, 6, 7}},
                                {{0, 1, 2, 3}, {4, 5, 6, 7}}};

// The face centre of the sub-cube toward octant O across axis I: the mean of the old cube's
// four corners on the point's side of the axis (stock adds them to 0.0, which is exact).
template <int O, int I>
inline double face(const double (&old)[8], double sr) {
    constexpr const int* f = kFace[I][(O >> I) & 1];
    return 0.25 * (((old[f[0]] + old[f[1]]) + old[f[2]]) + old[f[3]]) + sr;
}
// The midpoint of the sub-cube's edge along axis I from corner O.
template <int O, int I>
inline double edge(const double (&old)[8], double sr) {
    return 0.5 * (old[O & ~(1 << I)] + old[O | 1 << I]) + sr;
}

// One subdivision step toward octant O (bit i set: the point lies on the high side of the
// cube's centre on axis i): the seven new corners of the sub-cube, corner O kept, each from
// the old corners. Every sum is in stock's order so that the values agree to the last bit;
// the octant as a template argument makes every index a constant (written out: -O2 does not
// unroll), so the corners stay in registers.
template <int O>
inline void subdivide(double (&c)[8], double mean, const double* sr) {
    const double old[8] = {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]};
    c[~O & 7] = mean + sr[0];
    c[~(O ^ 1) & 7] = face<O, 0>(old, sr[1]);
    c[~(O ^ 2) & 7] = face<O, 1>(old, sr[2]);
    c[~(O ^ 4) & 7] = face<O, 2>(old, sr[3]);
    c[O ^ 1] = edge<O, 0>(old, sr[4]);
    c[O ^ 2] = edge<O, 1>(old, sr[5]);
    c[O ^ 4] = edge<O, 2>(old, sr[6]);
}

// The corner sums start from the lowest corner (stock adds it to 0.0, which is exact, no
// corner being -0).
inline double corner_mean(const double (&c)[8]) {
    return (((((((c[0] + c[1]) + c[2]) + c[3]) + c[4]) + c[5]) + c[6]) + c[7]) * 0.125;
}

// fnoise3 depends on the point only through its lattice cell (the point's and its unit cube's
// indices in steps of 1/2000), so a cell met again has the value already computed: shadow rays
// aimed at a patterned light's fixed sample points (-dj 0) come back to a few cells, and a
// colorfunc often asks the same point three times. A small direct-mapped memo per thread.
struct FractalMemo {
    static constexpr int kSize = 256;
    struct Entry {
        std::int64_t key[6];
        double value;
        bool valid;
    };
    Entry e[kSize];
};
thread_local FractalMemo t_fractal;

// The subdivision's lattice points do not depend on the values at them: which octant each level
// takes follows from the point's lattice coordinates alone. So every seed is found first, their
// hashes are taken in one loop that the compiler vectorises (with AVX2 where the processor has
// it), and the values are then combined level by level.
constexpr int kLevels = 10;                 // sub-cube sides 1000, 500, ..., 1 lattice steps
constexpr int kSeeds = 8 + 7 * kLevels + 2; // the first cube's corners, 7 a level; padded to 8s
using SeedArray = std::uint32_t[kSeeds];
using RandomArray = double[kSeeds];

constexpr std::int64_t kSide = static_cast<std::int64_t>(1.0 / kStep);
// A level's perturbation scale, the sub-cube's side in units: what stock computes as s*EPSILON.
constexpr double kScale[kLevels] = {
    (kSide >> 1) * kStep, (kSide >> 2) * kStep, (kSide >> 3) * kStep,  (kSide >> 4) * kStep,
    (kSide >> 5) * kStep, (kSide >> 6) * kStep, (kSide >> 7) * kStep,  (kSide >> 8) * kStep,
    (kSide >> 9) * kStep, (kSide >> 10) * kStep};
// What each seed's random number is multiplied by where it is used: 1 for the first cube's
// corners, its level's scale for the perturbations. The products are taken with the hashes, in
// the vectorised loop; a product is the same wherever it is taken.
struct SeedScales {
    double s[kSeeds];
};
constexpr SeedScales seed_scales() {
    SeedScales t{};
    for (int i = 0; i < kSeeds; ++i)
        t.s[i] = i >= 8 && i < 8 + 7 * kLevels ? kScale[(i - 8) / 7] : 1.0;
    return t;
}
constexpr SeedScales kSeedScale = seed_scales();

// QSR_PORTABLE_NOISE builds the plain loop alone (to compare the two, or for a compiler
// without function targets); both give the same values, lane by lane the same arithmetic.
void seed_randoms_plain(const SeedArray& s, RandomArray& r) {
    for (int i = 0; i < kSeeds; ++i)
        r[i] = kSeedScale.s[i] * seed_random(s[i]);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
__attribute__((target("avx2"))) void seed_randoms_avx2(const SeedArray& s, RandomArray& r) {
    for (int i = 0; i < kSeeds; ++i)
        r[i] = kSeedScale.s[i] * seed_random(s[i]);
}
// Set while the program starts (a static initializer: hence __builtin_cpu_init first).
const bool kHaveAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
// With AVX-512, the same loop sixteen seeds a vector: half the instructions. Only integer
// arithmetic, exact conversions, 1 - h 2^-30 (h 2^-30 exact, so fused or not the same) and one
// product: the same values. GCC is told to use the full width (clang does, and has no such
// option in a target).
#if defined(__clang__)
#define QSR_AVX512_TARGET "avx512f,avx512dq,avx512vl"
#else
#define QSR_AVX512_TARGET "avx512f,avx512dq,avx512vl,prefer-vector-width=512"
#endif
[[gnu::noinline]] __attribute__((target(QSR_AVX512_TARGET))) void
seed_randoms_avx512(const SeedArray& s, RandomArray& r) {
    for (int i = 0; i < kSeeds; ++i)
        r[i] = kSeedScale.s[i] * seed_random(s[i]);
}
const bool kHaveAvx512 =
    (__builtin_cpu_init(), __builtin_cpu_supports("avx512f") != 0 &&
                               __builtin_cpu_supports("avx512dq") != 0 &&
                               __builtin_cpu_supports("avx512vl") != 0);
#endif


// A level's seeds toward each octant, less the base seed (its cube's lowest corner's): the
// centre, the steps to the neighbouring lattice points toward the octant on each axis
// (negated where the point lies low), and what the base gains when the octant is taken.
struct LevelSeeds {
    std::uint32_t seed[8][8]; // [octant][point]; point 7 pads the row to 8
    std::uint32_t step[8];    // [octant]
};
constexpr LevelSeeds level_seeds(int level) {
    LevelSeeds t{};
    const std::uint32_t h = static_cast<std::uint32_t>(kSide >> (level + 1));
    for (int o = 0; o < 8; ++o) {
        const std::uint32_t b0 = o & 1, b1 = o >> 1 & 1, b2 = o >> 2 & 1;
        const std::uint32_t centre = 69u * h;
        const std::uint32_t d0 = b0 ? 17u * h : 0u - 17u * h, d1 = b1 ? 23u * h : 0u - 23u * h,
                            d2 = b2 ? 29u * h : 0u - 29u * h;
        const std::uint32_t at[8] = {centre,           centre + d0,      centre + d1,
                                     centre + d2,      centre + d1 + d2, centre + d0 + d2,
                                     centre + d0 + d1, 0u};
        for (int j = 0; j < 8; ++j)
            t.seed[o][j] = at[j];
        t.step[o] = (b0 ? 17u * h : 0u) + (b1 ? 23u * h : 0u) + (b2 ? 29u * h : 0u);
    }
    return t;
}
constexpr LevelSeeds kLevelSeeds[kLevels] = {level_seeds(0), level_seeds(1), level_seeds(2),
                                             level_seeds(3), level_seeds(4), level_seeds(5),
                                             level_seeds(6), level_seeds(7), level_seeds(8),
                                             level_seeds(9)};

// Which octant each level takes (bit i: the high side of axis i), from the point's place in the
// starting cube: on each axis alone, the place less the sub-cube's side where it lies beyond it.
inline void octants_plain(const std::int64_t (&target)[3], const std::int64_t (&start)[3],
                          int (&octants)[kLevels]) {
    std::int64_t r0 = target[0] - start[0], r1 = target[1] - start[1], r2 = target[2] - start[2];
#pragma GCC unroll 10
    for (int level = 0; level < kLevels; ++level) {
        const std::int64_t side = kSide >> (level + 1);
        const bool b0 = r0 > side, b1 = r1 > side, b2 = r2 > side;
        octants[level] = static_cast<int>(b0) + 2 * static_cast<int>(b1) + 4 * static_cast<int>(b2);
        r0 = b0 ? r0 - side : r0;
        r1 = b1 ? r1 - side : r1;
        r2 = b2 ? r2 - side : r2;
    }
}

// The cell's value from its octants; Avx2: built for AVX2, whose three-operand instructions
// spare the copies between registers (the same operations, no fused ones: AVX2 does not bring
// FMA).
template <bool Avx2>
[[gnu::always_inline]] inline double fractal_cell_as(const std::int64_t (&start)[3],
                                                     const int (&octants)[kLevels]) {
    // Corner j has bit i set when it lies on the high side of axis i.
    std::uint32_t base = 17u * static_cast<std::uint32_t>(start[0]) +
                         23u * static_cast<std::uint32_t>(start[1]) +
                         29u * static_cast<std::uint32_t>(start[2]);
    SeedArray seeds;
    const std::uint32_t s0 = static_cast<std::uint32_t>(kSide);
    for (int j = 0; j < 8; ++j)
        seeds[j] = base + ((j & 1) ? 17u * s0 : 0u) + ((j & 2) ? 23u * s0 : 0u) +
                   ((j & 4) ? 29u * s0 : 0u);
    // Unrolled, each level's table is a constant.
#pragma GCC unroll 10
    for (int level = 0; level < kLevels; ++level) {
        const int o = octants[level];
        const LevelSeeds& t = kLevelSeeds[level];
        std::uint32_t* at = seeds + 8 + 7 * level; // the 8th, padding, is the next level's first
        for (int j = 0; j < 8; ++j)
            at[j] = base + t.seed[o][j];
        base += t.step[o];
    }
    seeds[kSeeds - 2] = seeds[kSeeds - 1] = 0;
    RandomArray rnd;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
    if constexpr (Avx2) {
        if (kHaveAvx512)
            seed_randoms_avx512(seeds, rnd);
        else
            seed_randoms_avx2(seeds, rnd);
    }
    else
#endif
        seed_randoms_plain(seeds, rnd);
    double c[8];
    for (int j = 0; j < 8; ++j)
        c[j] = rnd[j];
    for (int level = 0;; ++level) {
        const double mean = corner_mean(c);
        if (level == kLevels) return mean;
        const double* r = rnd + 8 + 7 * level; // already scaled
        switch (octants[level]) {
        case 0: subdivide<0>(c, mean, r); break;
        case 1: subdivide<1>(c, mean, r); break;
        case 2: subdivide<2>(c, mean, r); break;
        case 3: subdivide<3>(c, mean, r); break;
        case 4: subdivide<4>(c, mean, r); break;
        case 5: subdivide<5>(c, mean, r); break;
        case 6: subdivide<6>(c, mean, r); break;
        case 7: subdivide<7>(c, mean, r); break;
        default: __builtin_unreachable(); // octants are 0..7: no range test before the jump

        }
    }
}

// floor(x) for |x| < 2^53 (every double there that is not an integer lies between two that
// are exact), without the library's call; floor(-0) gives +0, the same lattice index.
inline double floor_small(double x) {
    const double t = static_cast<double>(static_cast<std::int64_t>(x));
    return t > x ? t - 1.0 : t;
}

// A cell not in the memo (apart, so that finding one there saves no registers).
double fractal_cell_plain(const std::int64_t (&target)[3], const std::int64_t (&start)[3]) {
    int octants[kLevels];
    octants_plain(target, start, octants);
    return fractal_cell_as<false>(start, octants);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
// The octants with the three axes in the lanes of a vector: a compare, its sign bits (the
// octant), and the conditional subtraction, per level.
__attribute__((target("avx2"))) double fractal_cell_avx2(const std::int64_t (&target)[3],
                                                         const std::int64_t (&start)[3]) {
    int octants[kLevels];
    __m256i r = _mm256_set_epi64x(0, target[2] - start[2], target[1] - start[1],
                                  target[0] - start[0]);
#pragma GCC unroll 10
    for (int level = 0; level < kLevels; ++level) {
        const __m256i side = _mm256_set1_epi64x(kSide >> (level + 1));
        const __m256i beyond = _mm256_cmpgt_epi64(r, side);
        octants[level] = _mm256_movemask_pd(_mm256_castsi256_pd(beyond)); // lane 3: 0, not beyond
        r = _mm256_sub_epi64(r, _mm256_and_si256(beyond, side));
    }
    return fractal_cell_as<true>(start, octants);
}
#endif
double fractal_cell(const std::int64_t (&target)[3], const std::int64_t (&start)[3]) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
    if (kHaveAvx2) return fractal_cell_avx2(target, start);
#endif
    return fractal_cell_plain(target, start);
}

[[gnu::noinline]] double fractal_miss(FractalMemo::Entry& e, const std::int64_t (&target)[3],
                                      const std::int64_t (&lo)[3]) {
    e.value = fractal_cell(target, lo);
    e.valid = true;
    for (int i = 0; i < 3; ++i)
        e.key[i] = target[i], e.key[3 + i] = lo[i];
    return e.value;
}

} // namespace

namespace {

// fractal_noise's lookup; Avx2: built for AVX2 (three-operand forms, and floor one instruction
// there: SSE4.1's rounding).
template <bool Avx2>
[[gnu::always_inline]] inline double fractal_lookup(double x, double y, double z) {
    const auto floor_of = [](double v) { return Avx2 ? std::floor(v) : floor_small(v); };
    // Integer lattice in units of kStep; the starting cube is the unit cube holding the point.
    if (!(std::fabs(x) < kHuge && std::fabs(y) < kHuge && std::fabs(z) < kHuge)) return 0;
    static_assert(kHuge < 0x1p53, "floor_small's range");
    const double side = static_cast<double>(static_cast<std::int64_t>(1.0 / kStep));
    const std::int64_t target[3] = {static_cast<std::int64_t>(side * x),
                                    static_cast<std::int64_t>(side * y),
                                    static_cast<std::int64_t>(side * z)};
    const std::int64_t lo[3] = {static_cast<std::int64_t>(side * floor_of(x)),
                                static_cast<std::int64_t>(side * floor_of(y)),
                                static_cast<std::int64_t>(side * floor_of(z))};
    // The memo's slot: the top byte of a multiplicative hash of the six indices.
    constexpr std::uint64_t kMul = 0x9e3779b97f4a7c15u;
    const std::uint64_t hash =
        static_cast<std::uint64_t>(target[0]) * (kMul * kMul * kMul) +
        static_cast<std::uint64_t>(target[1]) * (kMul * kMul) +
        static_cast<std::uint64_t>(target[2]) * kMul +
        (static_cast<std::uint64_t>(lo[0]) ^ static_cast<std::uint64_t>(lo[1]) << 21 ^
         static_cast<std::uint64_t>(lo[2]) << 42) *
            (kMul * kMul * kMul * kMul);
    FractalMemo::Entry& e = t_fractal.e[hash >> 56];
    if (e.valid && e.key[0] == target[0] && e.key[1] == target[1] && e.key[2] == target[2] &&
        e.key[3] == lo[0] && e.key[4] == lo[1] && e.key[5] == lo[2])
        return e.value;
    return fractal_miss(e, target, lo);
}

double fractal_noise_plain(double x, double y, double z) {
    return fractal_lookup<false>(x, y, z);
}
double fractal_noise_plain_at(const double* x, int) {
    return fractal_lookup<false>(x[0], x[1], x[2]);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
__attribute__((target("avx2"))) double fractal_noise_avx2(double x, double y, double z) {
    return fractal_lookup<true>(x, y, z);
}
__attribute__((target("avx2"))) double fractal_noise_avx2_at(const double* x, int) {
    return fractal_lookup<true>(x[0], x[1], x[2]);
}
#endif

} // namespace

double fractal_noise(double x, double y, double z) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
    if (kHaveAvx2) return fractal_noise_avx2(x, y, z);
#endif
    return fractal_noise_plain(x, y, z);
}

double fractal_noise_portable(double x, double y, double z) {
    if (!(std::fabs(x) < kHuge && std::fabs(y) < kHuge && std::fabs(z) < kHuge)) return 0;
    const double side = static_cast<double>(static_cast<std::int64_t>(1.0 / kStep));
    const std::int64_t target[3] = {static_cast<std::int64_t>(side * x),
                                    static_cast<std::int64_t>(side * y),
                                    static_cast<std::int64_t>(side * z)};
    const std::int64_t lo[3] = {static_cast<std::int64_t>(side * floor_small(x)),
                                static_cast<std::int64_t>(side * floor_small(y)),
                                static_cast<std::int64_t>(side * floor_small(z))};
    return fractal_cell_plain(target, lo);
}

NoiseAt fractal_noise_at() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QSR_PORTABLE_NOISE)
    if (kHaveAvx2) return fractal_noise_avx2_at;
#endif
    return fractal_noise_plain_at;
}

double perlin_noise_slope_at(const double* x, int axis) {
    return perlin_noise_slope(x[0], x[1], x[2], axis);
}

double cal_rand(double x) {
    x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
    x += .785398163397447 - std::floor(x);
    x = 1e5 / x;
    return x - std::floor(x);
}

} // namespace rt::cal
