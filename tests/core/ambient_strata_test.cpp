// ambient_strata_test.cpp: the hemisphere samples' in-cell offsets: uniform in the cell over keys
// (so a cell's mean stays unbiased), spread across the cells of one hemisphere (so fewer land
// together than with independent jitter), and the same for the same key and stream.
#include "rtrace_core/ambient_strata.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace rt;

namespace {

// Chi-square of counts in a k x k grid of the unit square against a uniform spread.
double chi2(const std::vector<double>& a, const std::vector<double>& b, int k) {
    std::vector<int> cnt(static_cast<size_t>(k * k), 0);
    for (size_t i = 0; i < a.size(); ++i)
        ++cnt[static_cast<size_t>(static_cast<int>(a[i] * k) * k + static_cast<int>(b[i] * k))];
    const double e = static_cast<double>(a.size()) / (k * k);
    double x = 0;
    for (int c : cnt)
        x += (c - e) * (c - e) / e;
    return x;
}

} // namespace

TEST_CASE("strata_offset: uniform in the cell over keys", "[ambient][strata]") {
    Rng keys(7), rng(11);
    for (int n : {0, 1, 5}) {
        std::vector<double> a, b;
        for (int i = 0; i < 32000; ++i) {
            double x, y;
            strata_offset(static_cast<uint32_t>(keys.next_u64() >> 33), 37, n, rng, x, y);
            REQUIRE(x >= 0);
            REQUIRE(x < 1);
            REQUIRE(y >= 0);
            REQUIRE(y < 1);
            a.push_back(x);
            b.push_back(y);
        }
        // 8 x 8 bins: 63 degrees of freedom, so a uniform spread stays below 110 but for one
        // run in 10^5.
        CHECK(chi2(a, b, 8) < 110);
    }
}

TEST_CASE("strata_offset: spread across the cells of one hemisphere", "[ambient][strata]") {
    // The first samples of a 23 x 23 hemisphere (ad 512), their offsets binned 8 x 8: about 529
    // / 64 = 8.3 a bin. Independent jitter scatters the counts as a Poisson variable (chi-square
    // about 63); the strata keep them far more even.
    Rng keys(3), rng(5), indep(9);
    double sum_strata = 0, sum_indep = 0;
    const int trials = 40;
    for (int t = 0; t < trials; ++t) {
        const uint32_t key = static_cast<uint32_t>(keys.next_u64() >> 33);
        std::vector<double> a, b, ia, ib;
        for (int c = 0; c < 529; ++c) {
            double x, y;
            strata_offset(key, c, 0, rng, x, y);
            a.push_back(x);
            b.push_back(y);
            ia.push_back(indep.next());
            ib.push_back(indep.next());
        }
        sum_strata += chi2(a, b, 8);
        sum_indep += chi2(ia, ib, 8);
    }
    CHECK(sum_indep / trials == Approx(63).epsilon(0.25));
    CHECK(sum_strata / trials < 0.5 * sum_indep / trials);
}

TEST_CASE("strata_offset: the same offsets for the same key and stream", "[ambient][strata]") {
    Rng r1(42), r2(42);
    for (int c = 0; c < 100; ++c) {
        double a1, b1, a2, b2;
        strata_offset(12345u, c, c % 3, r1, a1, b1);
        strata_offset(12345u, c, c % 3, r2, a2, b2);
        REQUIRE(a1 == a2);
        REQUIRE(b1 == b2);
    }
}
