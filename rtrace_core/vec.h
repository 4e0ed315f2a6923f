// vec.h: double-precision 3-vectors and RGB colours used throughout the core.
#pragma once
#include <algorithm>
#include <cmath>

namespace rt {

struct Vec3 {
    double x = 0, y = 0, z = 0;
    Vec3() = default;
    constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
    double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
    Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
    Vec3& operator+=(const Vec3& o) { return *this = *this + o; }
    Vec3& operator-=(const Vec3& o) { return *this = *this - o; }
    Vec3& operator*=(double s) { return *this = *this * s; }
};
inline Vec3 operator*(double s, const Vec3& v) {
    return v * s;
}
inline double dot(const Vec3& a, const Vec3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length2(const Vec3& v) {
    return dot(v, v);
}
inline double length(const Vec3& v) {
    return std::sqrt(dot(v, v));
}
// Normalises in place and returns the old length (0 leaves the vector alone), as Radiance's
// normalize().
inline double normalize(Vec3& v) {
    double l = length(v);
    if (l > 0) v *= 1.0 / l;
    return l;
}
inline Vec3 normalized(Vec3 v) {
    normalize(v);
    return v;
}
inline Vec3 vmin(const Vec3& a, const Vec3& b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3 vmax(const Vec3& a, const Vec3& b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
// Grows the box [lo, hi] to hold p.
inline void grow_box(Vec3& lo, Vec3& hi, const Vec3& p) {
    lo = vmin(lo, p);
    hi = vmax(hi, p);
}
// Some unit vector perpendicular to unit vector n.
inline Vec3 perpendicular(const Vec3& n) {
    Vec3 a = std::fabs(n.x) < 0.6 ? Vec3(1, 0, 0)
                                  : (std::fabs(n.y) < 0.6 ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
    return normalized(cross(n, a));
}

// RGB radiance (W/sr/m^2 per channel, Radiance's units).
struct Color {
    double r = 0, g = 0, b = 0;
    Color() = default;
    constexpr Color(double r_, double g_, double b_) : r(r_), g(g_), b(b_) {}
    explicit constexpr Color(double v) : r(v), g(v), b(v) {}
    double operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    double& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    Color operator+(const Color& o) const { return {r + o.r, g + o.g, b + o.b}; }
    Color operator-(const Color& o) const { return {r - o.r, g - o.g, b - o.b}; }
    Color operator*(const Color& o) const { return {r * o.r, g * o.g, b * o.b}; }
    Color operator*(double s) const { return {r * s, g * s, b * s}; }
    Color& operator+=(const Color& o) { return *this = *this + o; }
    Color& operator*=(const Color& o) { return *this = *this * o; }
    Color& operator*=(double s) { return *this = *this * s; }
    bool is_black() const { return r <= 0 && g <= 0 && b <= 0; }
};
inline Color operator*(double s, const Color& c) {
    return c * s;
}
// Radiance's bright(): luminance-weighted brightness for standard primaries.
inline double bright(const Color& c) {
    return 0.265 * c.r + 0.670 * c.g + 0.065 * c.b;
}
// Radiance's intens(): the largest channel.
inline double intens(const Color& c) {
    return std::max(c.r, std::max(c.g, c.b));
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kFtiny = 1e-6; // Radiance's FTINY
constexpr double kHuge = 1e10;  // Radiance's FHUGE

} // namespace rt
