// mat_common.h: small helpers the material files share.
#pragma once
#include "rtrace_core/vec.h"

namespace rt {

// The mirror direction of d about n, given ndot = -dot(d, n).
inline Vec3 reflect_about(const Vec3& d, const Vec3& n, double ndot) {
    return d + n * (2 * ndot);
}

} // namespace rt
