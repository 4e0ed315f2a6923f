// ambient_strata.h: where in its cell each hemisphere sample goes: offsets that are uniform in
// the cell but spread across neighbouring cells instead of drawn independently (after Radiance's
// urand() table and multisamp(), which give stock rpict's -u- hemispheres their low noise).
#pragma once
#include "rtrace_core/rng.h"

#include <cstdint>

namespace rt {

// The in-cell offset (a, b) in [0, 1)^2 of sample n (0: the first) of cell `cell` in the
// hemisphere whose key is `key` (drawn once per hemisphere from its ray's stream): the stratum
// that (cell x 96289 ^ key) + n picks out of 2048 in a scrambled bit-reversal order, split into
// two dimensions by alternate bits, jittered within its 1/256 square by rng. Over random keys every
// offset is uniform in its cell, so a cell's mean is unbiased; for one key the cells' offsets
// follow the scrambled order, so fewer cells land together on the same side of an edge than with
// independent jitter (scenes/cornell: the spread of a cached hemisphere's value down by about a
// fifth, the same as stock's -u- against its -u+).
void strata_offset(uint32_t key, int cell, int n, Rng& rng, double& a, double& b);

} // namespace rt
