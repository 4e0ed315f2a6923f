// cal_noise.cpp: Perlin's improved noise, Radiance's fractal lattice noise and its rand().
#include "rtrace_core/cal/cal_noise.h"

#include <cmath>
#include <cstdint>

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

int perm(int i) {
    return kPerm[i & 0xff];
}

// Quintic fade 6t^5 - 15t^4 + 10t^3, in the nesting Perlin gives it.
double fade(double t) {
    return t * t * t * (t * (t * 6. - 15.) + 10.);
}
double mix(double t, double a, double b) {
    return a + t * (b - a);
}

// Dot product of (x,y,z) with one of the 12 edge directions picked by the low 4 bits.
double gradient(int hash, double x, double y, double z) {
    int h = hash & 15;
    double u = h < 8 ? x : y;
    double v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

constexpr double kStep = .0005; // Radiance's noise EPSILON: difference step and fractal unit

// Radiance's lattice hash: an integer polynomial in the seed, mapped to (-1,1]. The arithmetic
// wraps in 64 bits as stock's `long` does on LP64 machines.
double lattice_random(std::int64_t x, std::int64_t y, std::int64_t z) {
    std::uint64_t s = 17u * static_cast<std::uint64_t>(x) + 23u * static_cast<std::uint64_t>(y) +
                      29u * static_cast<std::uint64_t>(z);
    s = (s << 13) ^ s;
    std::uint64_t h = (s * (s * s * 15731u + 789221u) + 1376312589u) & 0x7fffffffu;
    return 1.0 - static_cast<double>(h) / 1073741824.0;
}

// Beyond this magnitude (or for NaN) the lattice index would not fit an integer; stock's
// result there is undefined; ours is 0 for fnoise3, and noise3 uses its period of 256 beyond 1e9.
constexpr double kHuge = 1e15;

double wrap256(double x) {
    return std::fabs(x) < 1e9 ? x : std::fmod(x, 256.0);
}

} // namespace

double perlin_noise(double x, double y, double z) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return 0;
    x = wrap256(x);
    y = wrap256(y);
    z = wrap256(z);
    // Unit cube holding the point, and the point's place within it.
    int ix = static_cast<int>(x) - (x < 0), iy = static_cast<int>(y) - (y < 0),
        iz = static_cast<int>(z) - (z < 0);
    x -= ix;
    y -= iy;
    z -= iz;
    ix &= 0xff;
    iy &= 0xff;
    iz &= 0xff;
    double u = fade(x), v = fade(y), w = fade(z);
    // Hashes of the cube's corners.
    int a = perm(ix) + iy, aa = perm(a) + iz, ab = perm(a + 1) + iz;
    int b = perm(ix + 1) + iy, ba = perm(b) + iz, bb = perm(b + 1) + iz;
    double near_z =
        mix(v, mix(u, gradient(perm(aa), x, y, z), gradient(perm(ba), x - 1, y, z)),
            mix(u, gradient(perm(ab), x, y - 1, z), gradient(perm(bb), x - 1, y - 1, z)));
    double far_z =
        mix(v, mix(u, gradient(perm(aa + 1), x, y, z - 1), gradient(perm(ba + 1), x - 1, y, z - 1)),
            mix(u, gradient(perm(ab + 1), x, y - 1, z - 1),
                gradient(perm(bb + 1), x - 1, y - 1, z - 1)));
    return mix(w, near_z, far_z);
}

namespace {

// The last point's noise and slopes, per thread: a texture asks noise3x, noise3y and noise3z at
// one point, and each slope needs the noise there (stock keeps the same).
struct NoiseMemo {
    double x = std::nan(""), y = 0, z = 0;
    double value = 0, slope[3] = {0, 0, 0};
    bool has_value = false, has_slope[3] = {false, false, false};
    void at(double px, double py, double pz) {
        if (px == x && py == y && pz == z) return;
        x = px, y = py, z = pz;
        has_value = has_slope[0] = has_slope[1] = has_slope[2] = false;
    }
};
thread_local NoiseMemo t_memo;

} // namespace

double perlin_noise_slope(double x, double y, double z, int axis) {
    NoiseMemo& m = t_memo;
    m.at(x, y, z);
    if (m.has_slope[axis]) return m.slope[axis];
    if (!m.has_value) {
        m.value = perlin_noise(x, y, z);
        m.has_value = true;
    }
    const double back = axis == 0   ? perlin_noise(x - kStep, y, z)
                        : axis == 1 ? perlin_noise(x, y - kStep, z)
                                    : perlin_noise(x, y, z - kStep);
    m.has_slope[axis] = true;
    return m.slope[axis] = (m.value - back) / kStep;
}

// The corners of the cube's faces: kFace[i][b], the four corners (ascending, the order stock sums
// them in) whose bit i is b.
constexpr int kFace[3][2][4] = {{{0, 2, 4, 6}, {1, 3, 5, 7}},
                                {{0, 1, 4, 5}, {2, 3, 6, 7}},
                                {{0, 1, 2, 3}, {4, 5, 6, 7}}};

double fractal_noise(double x, double y, double z) {
    // Integer lattice in units of kStep; the starting cube is the unit cube holding the point.
    if (!(std::fabs(x) < kHuge && std::fabs(y) < kHuge && std::fabs(z) < kHuge)) return 0;
    std::int64_t side = static_cast<std::int64_t>(1.0 / kStep);
    const double p[3] = {x, y, z};
    std::int64_t target[3], lo[3];
    for (int i = 0; i < 3; ++i) {
        target[i] = static_cast<std::int64_t>(side * p[i]);
        lo[i] = static_cast<std::int64_t>(side * std::floor(p[i]));
    }
    // Corner values, corner j having bit i set when it lies on the high side of axis i.
    double corner[8];
    for (int j = 0; j < 8; ++j)
        corner[j] = lattice_random(lo[0] + ((j & 1) ? side : 0), lo[1] + ((j & 2) ? side : 0),
                                   lo[2] + ((j & 4) ? side : 0));
    for (;;) {
        // The mean in stock's order (ascending), so that the values agree to the last bit.
        double mean = corner[0];
        for (int j = 1; j < 8; ++j)
            mean += corner[j];
        mean *= 0.125;
        if ((side >>= 1) == 0) return mean;
        const double scale = side * kStep;
        // The centre of the cube, perturbed in proportion to the cube's size.
        const std::int64_t c[3] = {lo[0] + side, lo[1] + side, lo[2] + side};
        const int octant = (target[0] > c[0]) | (target[1] > c[1]) << 1 | (target[2] > c[2]) << 2;
        // The neighbouring lattice coordinate, toward the point's octant, on each axis.
        const std::int64_t n[3] = {c[0] + ((octant & 1) ? side : -side),
                                   c[1] + ((octant & 2) ? side : -side),
                                   c[2] + ((octant & 4) ? side : -side)};
        // The seven lattice values this step adds do not depend on one another: all first.
        const double r[7] = {lattice_random(c[0], c[1], c[2]),   lattice_random(n[0], c[1], c[2]),
                             lattice_random(c[0], n[1], c[2]),   lattice_random(c[0], c[1], n[2]),
                             lattice_random(c[0], n[1], n[2]),   lattice_random(n[0], c[1], n[2]),
                             lattice_random(n[0], n[1], c[2])};
        corner[~octant & 7] = mean + scale * r[0];
        // Face centres of the sub-cube holding the point: means of the four face corners.
        for (int i = 0; i < 3; ++i) {
            const int* f = kFace[i][(octant >> i) & 1];
            const double sum = corner[f[0]] + corner[f[1]] + corner[f[2]] + corner[f[3]];
            corner[~(octant ^ 1 << i) & 7] = 0.25 * sum + scale * r[1 + i];
        }
        // Edge midpoints: means of the two edge ends.
        for (int i = 0; i < 3; ++i) {
            const double ends = corner[octant & ~(1 << i)] + corner[octant | 1 << i];
            corner[octant ^ 1 << i] = 0.5 * ends + scale * r[4 + i];
        }
        for (int i = 0; i < 3; ++i)
            if (octant >> i & 1) lo[i] += side;
    }
}

double cal_rand(double x) {
    x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
    x += .785398163397447 - std::floor(x);
    x = 1e5 / x;
    return x - std::floor(x);
}

} // namespace rt::cal
