// ambient_hessian.cpp: the edge integrals of the form factor and their derivatives, the triangle
// sum over a hemisphere's hit points, the 2x2 eigen-decomposition and the radius limits
// (Schwarzhaupt, Jensen & Jarosz 2012; derivation in the comments).
#include "rtrace_core/ambient_hessian.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rt {

EdgeTerm edge_term(const Vec3& a, const Vec3& b, const Vec3& n, const Vec3& u, const Vec3& w) {
    // With r(t) = a + t e, e = b - a, the edge's term is f = g k / (2 pi), g = n . (a x e) and
    // k = int_0^1 dt / Q(t), Q = |r|^2 = A + 2 B t + C t^2. Moving the point by x moves a and b by
    // -x, so grad g = n x e (g is linear: no second derivative), grad k = int 2 r / Q^2 and
    // Hess k = int (8 r r^T / Q^3 - 2 I / Q^2). With P_m = int Q^-m, T_m = int t Q^-m and
    // S_3 = int t^2 Q^-3 (closed forms below) those are 2 (a P_2 + e T_2) and
    // 8 (a a^T P_3 + (a e^T + e a^T) T_3 + e e^T S_3) - 2 I P_2.
    EdgeTerm out;
    const Vec3 e = b - a;
    const double A = dot(a, a), B = dot(a, e), C = dot(e, e), Q1 = dot(b, b);
    const Vec3 axe = cross(a, e);
    const double D = dot(axe, axe); // A C - B^2
    if (!(A > 0) || !(Q1 > 0) || !(C > 0) || !(D > 1e-12 * A * C)) return out;
    const double sd = std::sqrt(D);
    const double P1 = std::atan2(sd, dot(a, b)) / sd; // the angle subtended over |a x e|
    // d/dt [(C t + B) / Q^m] = (1 - 2m) C / Q^m + 2 m D / Q^(m+1), and C t + B is e.b at t = 1.
    const double eb = B + C;
    const double P2 = (eb / Q1 - B / A + C * P1) / (2 * D);
    const double P3 = (eb / (Q1 * Q1) - B / (A * A) + 3 * C * P2) / (4 * D);
    // t = ((C t + B) - B) / C, and (C t + B) / Q^m integrates to Q^(1-m) / (2 (1 - m)).
    const double T2 = (0.5 * (1 / A - 1 / Q1) - B * P2) / C;
    const double T3 = (0.25 * (1 / (A * A) - 1 / (Q1 * Q1)) - B * P3) / C;
    // C t^2 = Q - 2 B t - A.
    const double S3 = (P2 - 2 * B * T3 - A * P3) / C;

    const double g = dot(n, axe);
    const Vec3 gg = cross(n, e);
    const double gu = dot(gg, u), gw = dot(gg, w);
    const double au = dot(a, u), aw = dot(a, w), eu = dot(e, u), ew = dot(e, w);
    const double ku = 2 * (au * P2 + eu * T2), kw = 2 * (aw * P2 + ew * T2);
    const double kuu = 8 * (au * au * P3 + 2 * au * eu * T3 + eu * eu * S3) - 2 * P2;
    const double kuw = 8 * (au * aw * P3 + (au * ew + eu * aw) * T3 + eu * ew * S3);
    const double kww = 8 * (aw * aw * P3 + 2 * aw * ew * T3 + ew * ew * S3) - 2 * P2;
    const double s = 1 / (2 * kPi);
    out.f = s * g * P1;
    out.g[0] = s * (gu * P1 + g * ku);
    out.g[1] = s * (gw * P1 + g * kw);
    out.h[0] = s * (2 * gu * ku + g * kuu);
    out.h[1] = s * (gu * kw + gw * ku + g * kuw);
    out.h[2] = s * (2 * gw * kw + g * kww);
    return out;
}

Eigen2 eigen_sym2(double huu, double huw, double hww) {
    Eigen2 r;
    const double m = 0.5 * (huu + hww), d = std::hypot(0.5 * (huu - hww), huw);
    const double hi = m + d, lo = m - d; // hi >= lo; hi's axis at angle phi
    const double phi = 0.5 * std::atan2(2 * huw, huu - hww);
    double c = std::cos(phi), s = std::sin(phi);
    if (std::fabs(hi) >= std::fabs(lo)) {
        r.value[0] = hi;
        r.value[1] = lo;
    } else {
        r.value[0] = lo;
        r.value[1] = hi;
        const double t = c; // lo's axis is hi's turned 90 degrees
        c = -s;
        s = t;
    }
    r.axis[0][0] = c;
    r.axis[0][1] = s;
    r.axis[1][0] = -s;
    r.axis[1][1] = c;
    return r;
}

IrradianceField triangle_field(int n, const std::vector<Vec3>& pts, const std::vector<double>& val,
                               const Vec3& nrm, const Vec3& u, const Vec3& w) {
    IrradianceField F;
    if (n < 2) return F;
    auto at = [n](int i, int j) { return i * n + j; };
    // Quad (i, j) is cut by the diagonal from (i, j + 1) to (i + 1, j) into triangle 1,
    // (i,j) -> (i,j+1) -> (i+1,j), and triangle 2, (i+1,j+1) -> (i+1,j) -> (i,j+1): the same
    // turning sense in the grid. Each carries its farthest vertex's value (t1, t2).
    const int m = n - 1;
    std::vector<double> t1(static_cast<size_t>(m * m)), t2(t1.size());
    auto farthest = [&](int p, int q, int r) {
        const double dp = length2(pts[p]), dq = length2(pts[q]), dr = length2(pts[r]);
        return dp >= dq && dp >= dr ? val[p] : dq >= dr ? val[q] : val[r];
    };
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
            t1[static_cast<size_t>(i * m + j)] = farthest(at(i, j), at(i, j + 1), at(i + 1, j));
            t2[static_cast<size_t>(i * m + j)] =
                farthest(at(i + 1, j + 1), at(i + 1, j), at(i, j + 1));
        }
    auto T1 = [&](int i, int j) { return t1[static_cast<size_t>(i * m + j)]; };
    auto T2 = [&](int i, int j) { return t2[static_cast<size_t>(i * m + j)]; };
    // Summed over triangles, every edge counts once per side with the value of that side's
    // triangle, in opposite directions: it adds (value on its left - value on its right) times its
    // term, which is exactly 0 between triangles of the same value (the same farthest vertex, or a
    // uniform patch): those edges are skipped.
    auto add = [&](double c, int a, int b) {
        if (c == 0) return;
        const EdgeTerm x = edge_term(pts[a], pts[b], nrm, u, w);
        F.e += c * x.f;
        for (int k = 0; k < 2; ++k)
            F.g[k] += c * x.g[k];
        for (int k = 0; k < 3; ++k)
            F.h[k] += c * x.h[k];
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (j < m) // (i,j) -> (i,j+1): triangle 1 of quad (i, j), triangle 2 of (i - 1, j)
                add((i < m ? T1(i, j) : 0) - (i > 0 ? T2(i - 1, j) : 0), at(i, j), at(i, j + 1));
            if (i < m) // (i,j) -> (i+1,j): triangle 2 of quad (i, j - 1), triangle 1 of (i, j)
                add((j > 0 ? T2(i, j - 1) : 0) - (j < m ? T1(i, j) : 0), at(i, j), at(i + 1, j));
            if (i < m && j < m) // the diagonal (i,j+1) -> (i+1,j)
                add(T1(i, j) - T2(i, j), at(i, j + 1), at(i + 1, j));
        }
    if (F.e < 0) { // the grid turned the other way round as seen along the normal
        F.e = -F.e;
        for (double& g : F.g)
            g = -g;
        for (double& h : F.h)
            h = -h;
    }
    return F;
}

AnisoRadii hessian_radii(const IrradianceField& f, const Vec3& u, const Vec3& w, double minr,
                         double maxr, double weight, bool use_gradient) {
    AnisoRadii ar;
    const Eigen2 eg = eigen_sym2(f.h[0], f.h[1], f.h[2]);
    for (int k = 0; k < 2; ++k) {
        ar.axis[k] = normalized(u * eg.axis[k][0] + w * eg.axis[k][1]);
        const double l = std::fabs(eg.value[k]);
        ar.r[k] = l > kFtiny * kFtiny ? std::sqrt(std::sqrt(4 / l)) : maxr;
        if (use_gradient) {
            ar.gpos[k] = f.g[0] * eg.axis[k][0] + f.g[1] * eg.axis[k][1];
            if (ar.r[k] * std::fabs(ar.gpos[k]) > 1) ar.r[k] = 1 / std::fabs(ar.gpos[k]);
        }
    }
    if (ar.r[0] > ar.r[1]) ar.r[0] = ar.r[1];
    if (ar.r[0] < minr) {
        ar.r[0] = minr;
        ar.r[1] = std::max(ar.r[1], minr);
    }
    const double s = 1 / std::sqrt(weight);
    ar.r[0] *= s;
    ar.r[1] = std::min(ar.r[1] * s, 2 * ar.r[0]);
    if (ar.r[1] > maxr) {
        ar.r[1] = maxr;
        ar.r[0] = std::min(ar.r[0], maxr);
    }
    const double g2 =
        ar.gpos[0] * ar.gpos[0] * ar.r[0] * ar.r[0] + ar.gpos[1] * ar.gpos[1] * ar.r[1] * ar.r[1];
    if (g2 > 1) {
        ar.gpos[0] /= std::sqrt(g2);
        ar.gpos[1] /= std::sqrt(g2);
    }
    return ar;
}

void limit_by_occluders(AnisoRadii& ar, const std::vector<Vec3>& horizon, double overhead,
                        double aa, double minr) {
    if (!(aa > 0) || overhead <= ar.r[0] * aa) return;
    const double aa2 = aa * aa;
    // Nearest first: the nearest point of a wall, once outside, takes the rest of it along.
    std::vector<std::pair<double, size_t>> order(horizon.size());
    for (size_t i = 0; i < horizon.size(); ++i)
        order[i] = {length2(horizon[i]), i};
    std::sort(order.begin(), order.end());
    for (const auto& o : order) {
        const Vec3& q = horizon[o.second];
        const double qk[2] = {std::fabs(dot(q, ar.axis[0])), std::fabs(dot(q, ar.axis[1]))};
        const double t[2] = {qk[0] / ar.r[0] * (qk[0] / ar.r[0]),
                             qk[1] / ar.r[1] * (qk[1] / ar.r[1])};
        if (t[0] + t[1] >= aa2) continue; // outside the reach
        // Shrinking axis k to |q_k| / sqrt(aa^2 - t_j) puts q on the ellipse; take the axis that
        // keeps the larger part of its radius (one always can: t_j < aa^2).
        double best = -1, rk = 0;
        int k = 0;
        for (int c = 0; c < 2; ++c) {
            const double rest = aa2 - t[1 - c];
            if (rest <= 0) continue;
            const double r = qk[c] / std::sqrt(rest);
            if (r / ar.r[c] > best) {
                best = r / ar.r[c];
                rk = r;
                k = c;
            }
        }
        if (best >= 0) ar.r[k] = std::min(ar.r[k], std::max(minr, rk));
    }
}

} // namespace rt
