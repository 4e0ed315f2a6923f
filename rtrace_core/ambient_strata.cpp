// ambient_strata.cpp: the scrambled order of 2048 strata and the split of a stratum into two
// dimensions (ambient_strata.h says what they are for).
#include "rtrace_core/ambient_strata.h"

#include <array>

namespace rt {
namespace {

constexpr uint32_t kStrata = 2048;

// A scrambled bit-reversal permutation of 0..2047: each doubling of the table turns entry p into
// the pair 2p, 2p + 1, the two put at i and i + size in an order drawn from a fixed seed (as
// Radiance's initurand() builds its table), so the permutation is the same in every run.
const std::array<uint16_t, kStrata>& strata_order() {
    static const std::array<uint16_t, kStrata> perm = [] {
        std::array<uint16_t, kStrata> p{};
        Rng g(0x5eed);
        for (uint32_t off = 1; off < kStrata; off <<= 1)
            for (uint32_t i = off; i-- > 0;) {
                p[i + off] = p[i] = static_cast<uint16_t>(p[i] << 1);
                if (g.next_u64() & 1)
                    ++p[i];
                else
                    ++p[i + off];
            }
        return p;
    }();
    return perm;
}

} // namespace

void strata_offset(uint32_t key, int cell, int n, Rng& rng, double& a, double& b) {
    const uint32_t idx =
        (((static_cast<uint32_t>(cell) * 96289u) ^ key) + static_cast<uint32_t>(n)) & (kStrata - 1);
    double r = (strata_order()[idx] + rng.next()) / kStrata;
    // Alternate base-4 digits' bits to the two dimensions (Radiance's multisamp()): eight digits,
    // a 256 x 256 grid, then jitter within the grid square.
    int t0 = 0, t1 = 0;
    for (int k = 0; k < 8; ++k) {
        const int q = static_cast<int>(r * 4);
        r = r * 4 - q;
        t0 = 2 * t0 + (q & 1);
        t1 = 2 * t1 + ((q >> 1) & 1);
    }
    a = (t0 + rng.next()) / 256.0;
    b = (t1 + rng.next()) / 256.0;
}

} // namespace rt
