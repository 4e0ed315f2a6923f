// hit_ties.cpp: the tie rules of stock's intersection tests, as hit_ties.h describes them.
#include "rtrace_core/hit_ties.h"

#include "rtrace_core/scene.h"

#include <cmath>

namespace rt {

bool tie_same_distance(double a, double b) {
    return std::fabs(a - b) <= 1e-12 * (std::fabs(a) + std::fabs(b));
}

bool tie_second_wins(const TieHit& x, const TieHit& y) {
    if (y.placed) return y.t < x.t && !tie_same_distance(x.t, y.t);
    if (y.t < x.t - kTieWindow) return true;
    if (y.t > x.t + kTieWindow) return false;
    if (x.transparent != y.transparent) return x.transparent;
    if (x.front != y.front) return y.front;
    return y.rank > x.rank;
}

bool tie_transparent(const Material* m) {
    if (!m) return false;
    auto nonzero = [&](size_t i) { return m->sargs.size() > 5 && m->sargs[i] != "0"; };
    switch (m->type) {
    case MatType::Trans:
    case MatType::Trans2:
    case MatType::Dielectric:
    case MatType::Interface:
    case MatType::Glass:
        return true;
    case MatType::BrtdFunc: // with a transmission given
        return nonzero(3) || nonzero(4) || nonzero(5);
    case MatType::WgmdFunc:
        return nonzero(5);
    default:
        return false;
    }
}

} // namespace rt
