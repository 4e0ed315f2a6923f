// data_file_test.cpp: .dat files: reading, interpolation and extrapolation as stock, errors.
#include "rtrace_core/cal/data_file.h"
#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

using namespace rt::cal;

namespace {
const char* kTwoD = "# two dimensions: x evenly 0..2 in 3 points, y given points\n"
                    "2\n0 2 3\n0 0 4  1 1.5 3 7\n"
                    "1 2 3 4\n5 6 7 8\n9 10 12 15\n";
std::string error_of(const std::string& text) {
    try {
        DataFile::parse(text, "t.dat");
    } catch (const rt::Error& e) {
        return e.what();
    }
    return "(no error)";
}
} // namespace

TEST_CASE("2-D data interpolates and extrapolates as stock Radiance", "[cal][data]") {
    DataFile d = DataFile::parse(kTwoD, "t2.dat");
    REQUIRE(d.dimensions() == 2);
    // Made with stock Radiance 6.1's rtrace: `void brightdata pat 5 noop t2.dat . Px Py` on a
    // glow of radiance 1 over z=0, rays from (x,y,1) down, `rtrace -h -ov -ab 0`.
    struct Ref {
        double x, y, v;
    } refs[] = {{0.5, 1.2, 3.400000}, {1, 2, 6.333333},        {1.9, 6.5, 13.95},
                {2.5, 3, 14.5},       {3.7, 1.1, 3.567568},    {-1.5, 8, 0.1666667},
                {0, 0.2, 0},          {40, -30, 4.838710e-03}, {0.25, 15, 1.5}};
    for (const Ref& r : refs) {
        INFO(r.x << " " << r.y);
        CHECK(d.value({r.x, r.y}) == Approx(r.v).epsilon(2e-6).margin(1e-7));
    }
    // On the points themselves the value is the datum.
    CHECK(d.value({1, 3}) == 7);
    CHECK(d.value({2, 7}) == 15);
}

TEST_CASE("1-D data: decreasing given points and even spacing", "[cal][data]") {
    DataFile even = DataFile::parse("1\n10 20 3\n0 1 4\n", "e.dat");
    CHECK(even.value({15}) == 1);
    CHECK(even.value({17.5}) == 2.5);
    CHECK(even.value({25}) == 7); // one division beyond: linear
    DataFile down = DataFile::parse("1 0 0 3 5 2 1  10 20 30", "d.dat");
    CHECK(down.value({2}) == 20);
    CHECK(down.value({3.5}) == 15);
    CHECK(down.value({1.5}) == 25);
}

TEST_CASE(".dat errors name the file and line", "[cal][data]") {
    CHECK(error_of("7\n") == "t.dat:1: bad number of dimensions 7 (1 to 6)");
    CHECK(error_of("1\n0 1 1\n5") == "t.dat:2: a dimension needs at least 2 points");
    CHECK(error_of("1\n0 1 3\n1 2") == "t.dat:3: unexpected end of file (expected data value)");
    CHECK(error_of("1\n0 1 2\n1 x") == "t.dat:3: bad data value \"x\"");
    CHECK(error_of("1\n0 0 3 1 3 2\n1 2 3") == "t.dat:2: points of dimension 1 are not monotonic");
    CHECK(error_of("2\n0 1 20000\n0 1 20000\n") == "t.dat:3: data array too large");
    CHECK(error_of("1 0 1 2  4 5 # comment\n") == "(no error)");
    CHECK_THROWS_WITH(DataFile::load(SearchPath{{"/nonexistent"}}, "none.dat"),
                      "cannot find data file \"none.dat\"");
}
