// anchor_store_test.cpp: the anchors' values by cell row (qsr::AnchorStore): read back as added,
// cell by cell in the order of adding, from memory or the file, and a few rows held at a time
// however tall the grid when rows are committed and released as a render goes down.
#include "selective/anchor_store.h"

#include <catch2/catch.hpp>

#include <thread>
#include <vector>

namespace {

qsr::AnchorValue value(int cx, int cy, int k) {
    qsr::AnchorValue v;
    v.p = rt::Vec3(cx, cy, k);
    v.n = rt::Vec3(0, 0, 1);
    v.surf = cx * 7 + cy * 3 + k;
    v.v = rt::Color(0.1 * cx, 0.01 * cy, k);
    return v;
}

// How many values cell (cx, cy) gets: none, one, or (now and then) three.
int values_in(int cx, int cy) {
    return (cx + 2 * cy) % 5 == 0 ? 0 : (cx * cy) % 11 == 3 ? 3 : 1;
}

bool same(const qsr::AnchorValue& a, const qsr::AnchorValue& b) {
    return a.p.x == b.p.x && a.p.y == b.p.y && a.p.z == b.p.z && a.surf == b.surf &&
           a.v.r == b.v.r && a.v.g == b.v.g && a.v.b == b.v.b;
}

void check_row(qsr::AnchorStore& s, int cy) {
    const qsr::AnchorStore::Row& r = s.row(cy);
    for (int cx = 0; cx < s.width(); ++cx) {
        INFO("cell " << cx << "," << cy);
        REQUIRE(r.count(cx) == values_in(cx, cy));
        for (int k = 0; k < r.count(cx); ++k)
            REQUIRE(same(r.at(cx)[k], value(cx, cy, k)));
    }
}

} // namespace

TEST_CASE("anchor values: read back as added, a few rows held however tall the grid",
          "[anchor_store]") {
    const int cw = 23, ch = 400;
    qsr::AnchorStore s(cw, ch);
    size_t most = 0;
    // The first pass: two threads fill each band of 4 rows (odd and even columns, each cell's
    // values in order), committed once the band is done.
    for (int b = 0; b < ch; b += 4) {
        std::vector<std::thread> th;
        for (int t = 0; t < 2; ++t)
            th.emplace_back([&, t] {
                for (int cy = b; cy < b + 4; ++cy)
                    for (int cx = t; cx < cw; cx += 2)
                        for (int k = 0; k < values_in(cx, cy); ++k)
                            s.add(cx, cy, value(cx, cy, k));
            });
        for (auto& t : th)
            t.join();
        most = std::max(most, s.rows_held());
        s.commit_below(b + 4);
    }
    REQUIRE(most == 4);
    REQUIRE(s.rows_held() == 0);
    // The second pass: each row with the ones beside it, released behind.
    for (int cy = 0; cy < ch; ++cy) {
        for (int y = std::max(0, cy - 1); y <= std::min(ch - 1, cy + 1); ++y)
            check_row(s, y);
        s.release_below(cy - 1);
        most = std::max(most, s.rows_held());
    }
    REQUIRE(most <= 4);
    // Anywhere again after release (refinement), and a row past the grid reads empty.
    check_row(s, 17);
    check_row(s, 3);
    REQUIRE(s.row(ch).count(0) == 0);
}

TEST_CASE("anchor values: rows not committed read empty, and take no values once committed",
          "[anchor_store]") {
    qsr::AnchorStore s(4, 10);
    s.add(1, 2, value(1, 2, 0));
    REQUIRE(s.row(2).count(1) == 0); // not committed yet
    s.commit_below(3);
    REQUIRE(s.row(2).count(1) == 1);
    REQUIRE(s.row(0).count(1) == 0);
    REQUIRE_THROWS(s.add(0, 1, value(0, 1, 0)));
    s.commit_below(99); // at most the grid's height
    REQUIRE(s.row(9).count(3) == 0);
}
