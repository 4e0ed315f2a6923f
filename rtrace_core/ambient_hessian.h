// ambient_hessian.h: anisotropic record radii from the irradiance Hessian (Schwarzhaupt, Jensen &
// Jarosz 2012, "Practical Hessian-based error control for irradiance caching"), the positional
// gradient from the same triangles, and the radius limit by nearby occluders.
#pragma once
#include "rtrace_core/vec.h"

#include <vector>

namespace rt {

// The part of a polygon's form factor that one of its edges contributes, seen from the origin
// with unit normal n: f = theta (n . unit(a x b)) / (2 pi) for the edge from a to b (positions
// relative to the point), with its gradient and Hessian with respect to moving the point in the
// tangent plane (unit axes u, w). Summed over a polygon's edges in order this is the polygon's
// form factor (Lambert), and sums of the derivatives are the form factor's derivatives, which is
// what makes the Hessian of irradiance cheap: the edge integral int_0^1 dt / |a + t e|^2 and its
// moments have closed forms. Reversing the edge negates every term.
struct EdgeTerm {
    double f = 0;
    double g[2] = {0, 0};    // d f / d(u, w)
    double h[3] = {0, 0, 0}; // d2 f / du2, du dw, dw2
};
EdgeTerm edge_term(const Vec3& a, const Vec3& b, const Vec3& n, const Vec3& u, const Vec3& w);

// Eigen-decomposition of the symmetric 2x2 matrix [[huu, huw], [huw, hww]]: value[0] is the one
// of larger magnitude and axis[0] its unit eigenvector (in (u, w) coordinates); axis[1] is
// axis[0] turned 90 degrees.
struct Eigen2 {
    double value[2] = {0, 0};
    double axis[2][2] = {{1, 0}, {0, 1}};
};
Eigen2 eigen_sym2(double huu, double huw, double hww);

// The irradiance of an n x n grid of hemisphere hit points (cell (i, j) at index i * n + j,
// positions relative to the sample point), each triangle of neighbours carrying the value of its
// farthest vertex (the surface behind a silhouette), and its tangent-plane gradient and Hessian
// with respect to moving the sample point (Schwarzhaupt et al. 2012, section 4). Values are
// relative (mean about 1), so the derivatives are over the irradiance.
struct IrradianceField {
    double e = 0;
    double g[2] = {0, 0};
    double h[3] = {0, 0, 0};
};
IrradianceField triangle_field(int n, const std::vector<Vec3>& pts, const std::vector<double>& val,
                               const Vec3& nrm, const Vec3& u, const Vec3& w);

// Anisotropic radii along the unit tangent axes axis[0], axis[1] (r[0] <= r[1] out of
// hessian_radii(); the occluder limit may shrink either); gpos the positional gradient over the
// value along them (capped so that it changes the value by at most 1 within the radii).
struct AnisoRadii {
    double r[2] = {0, 0};
    Vec3 axis[2];
    double gpos[2] = {0, 0};
};

// Radii from the field's Hessian: (4 / |lambda|)^(1/4) along each eigenvector, Radiance 6.1's
// rule (lambda is in 1/length^2, so these radii go as the square root of the scene's length unit:
// a scene in millimetres gets radii about 30 times smaller, relative to the scene, than the same
// scene in metres), no larger than 1 / |gradient| along each axis, then within -ar's limits as the
// split-sphere radius is: r[0] at least minr, both over sqrt(weight), r[1] at most 2 r[0] and both
// at most maxr. A vanishing eigenvalue gives maxr along its axis. With use_gradient false the
// gradient neither limits the radii nor is returned (a field of no light: the geometric Hessian
// alone).
AnisoRadii hessian_radii(const IrradianceField& f, const Vec3& u, const Vec3& w, double minr,
                         double maxr, double weight, bool use_gradient);

// Nearby occluders (the hemisphere's horizon samples that hit something close, such as the wall
// of a corner): an occluder at tangent offset q from the point that lies inside the reach ellipse
// (q.axis0 / r0)^2 + (q.axis1 / r1)^2 < aa^2 shrinks one axis until the ellipse passes through
// it (the one that keeps the larger part of its radius; nearest occluders first), no lower than
// minr: a record then does not reach across the wall
// (Radiance 6.1 flags such directions and tests for a leak at each lookup instead). Skipped when
// the mean distance overhead is within the reach (a low ceiling: everything is near).
// horizon: offsets of the horizon samples; overhead: their mean distance for the middle half of
// the cells' directions.
void limit_by_occluders(AnisoRadii& ar, const std::vector<Vec3>& horizon, double overhead,
                        double aa, double minr);

} // namespace rt
