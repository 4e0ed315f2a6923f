// rng.h: the renderer's random numbers: the splitmix64 stream, each pixel's seed, and the -pj
// jitter drawn from it, so that every plan (rpict's -ps, the selective plans, qsrtrace's rays)
// puts a pixel's ray in the same place.
#pragma once
#include <cstdint>

namespace rt {

// Deterministic per-pixel random numbers (splitmix64): the same pixel always gets the same stream,
// whatever thread renders it.
struct Rng {
    uint64_t state = 0;
    explicit Rng(uint64_t seed = 0) : state(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    uint64_t next_u64() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double next() { return (next_u64() >> 11) * (1.0 / 9007199254740992.0); } // [0,1)
};

// 64-bit mix of pixel coordinates and a seed: the pixel's own random stream.
inline uint64_t pixel_seed(int x, int y, uint64_t seed) {
    uint64_t h = seed ^ 0x51AFD7ED558CCD6Bull;
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(x)) * 0xD6E8FEB86659FD93ull;
    h = (h ^ (h >> 32)) * 0xC4CEB9FE1A85EC53ull;
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(y)) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 32);
}

// rpict's -pj: the offset of a pixel's ray from the pixel's centre, pj * [-0.5, 0.5) in x and
// then y (in pixels), drawn from a stream of its own beside the pixel's seed (no jitter when pj
// is not above 0). The ray itself is traced with Rng(seed).
struct Jitter {
    double x = 0, y = 0;
};
inline Jitter pixel_jitter(uint64_t seed, double pj) {
    Jitter j;
    if (pj > 0) {
        Rng jr(seed ^ 0xA5A5A5A5ull);
        j.x = pj * (0.5 - jr.next());
        j.y = pj * (0.5 - jr.next());
    }
    return j;
}

} // namespace rt
