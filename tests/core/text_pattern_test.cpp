// text_pattern_test.cpp: polygon fonts, stock's three text spacings worked out by hand, and
// points on and off the glyphs of text laid on a plane.
#include "rtrace_core/error.h"
#include "rtrace_core/text_pattern.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace rt;

namespace {
// 'A' a square from 50 to 200 in both directions, ' ' a space, 'h' a glyph wholly above 128.
const char* const kFont = "# a test font\n65 4\n50 50  200 50  200 200  50 200\n"
                          "32 0\n104 3 150 150 250 150 200 250 # high\n";
std::shared_ptr<const Font> font() {
    return std::make_shared<const Font>(Font::parse(kFont, "t.fnt"));
}
std::string error_of(const std::string& text) {
    try {
        Font::parse(text, "bad.fnt");
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}
} // namespace

TEST_CASE("font: glyphs, extents from 128 as stock keeps them, the mean width", "[text]") {
    Font f = Font::parse(kFont, "t.fnt");
    REQUIRE(f.glyph('A'));
    CHECK(f.glyph('A')->vertices() == 4);
    CHECK(f.glyph('A')->left == 50);
    CHECK(f.glyph('A')->right == 200);
    CHECK(f.glyph('h')->left == 128); // the extent starts at 128 and only grows
    CHECK(f.glyph('h')->bottom == 128);
    CHECK(f.glyph(' ')->vertices() == 0);
    CHECK_FALSE(f.glyph('B'));
    CHECK(f.mean_width() == (150 + 122) / 2); // the space has no extent and does not count
    CHECK(Font::inside(*f.glyph('A'), 100.5, 120.25));
    CHECK_FALSE(Font::inside(*f.glyph('A'), 20, 120));
    CHECK_FALSE(Font::inside(*f.glyph('A'), 100, 210));
    CHECK(Font::inside(*f.glyph('h'), 200, 200));
    CHECK_FALSE(Font::inside(*f.glyph('h'), 160, 240)); // in the extent, outside the triangle
}

TEST_CASE("font: malformed files are one-line errors with the line", "[text]") {
    CHECK(error_of("65 2\n1 2\nx 4\n") == "bad.fnt:3: non-integer \"x\"");
    CHECK(error_of("65 1 1 2\n65 1 1 2\n") == "bad.fnt:2: duplicate character 65");
    CHECK(error_of("300 0\n") == "bad.fnt:1: illegal character code 300");
    CHECK(error_of("65 2 1 2 3 256\n") == "bad.fnt:1: bad vertex for character 65");
    CHECK(error_of("65 2 1 2\n") == "bad.fnt:1: bad vertex for character 65");
    CHECK(error_of("65 -1\n") == "bad.fnt:1: bad number of vertices (-1) for character 65");
}

TEST_CASE("text spacing: uniform, squeezed and proportional as stock's font.c", "[text]") {
    Font f = Font::parse("65 4\n50 50  200 50  200 200  50 200\n", "sq.fnt");
    REQUIRE(f.mean_width() == 150);
    TextLine u = uniform_line("AB A", f);
    CHECK(u.advance == std::vector<int>{0, 255, 0, 0, 255});
    CHECK(u.width == 510);
    // Squeezed by 20: half before the first glyph, glyph extents, 20 between, half after.
    TextLine s = squeezed_line("AA", f, 20);
    CHECK(s.advance == std::vector<int>{-30, 170, 220});
    CHECK(s.width == 360);
    // Proportional: the run of two characters stretched to 2 * (150 + 20), the difference (-50)
    // shared out over its two advances.
    TextLine p = proportional_line("AA", f, 20, 3);
    CHECK(p.advance == std::vector<int>{-30, 145, 195});
    CHECK(p.width == 310);
}

TEST_CASE("text on a plane: cells along right, lines along down", "[text]") {
    // Cells 2 units wide along x, lines 1 unit along -y; the anchor at the upper left.
    TextPattern t(font(), {"A", "hA"}, Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, -1, 0), false, 0);
    CHECK(t.foreground(Vec3(1, -0.5, 3)));         // the plane's normal does not matter
    CHECK_FALSE(t.foreground(Vec3(0.2, -0.5, 0))); // left of the glyph, in its cell
    CHECK_FALSE(t.foreground(Vec3(1, 0.5, 0)));    // above the text
    CHECK_FALSE(t.foreground(Vec3(-1, -0.5, 0)));  // left of the anchor
    CHECK_FALSE(t.foreground(Vec3(3, -0.5, 0)));   // past the end of line 0
    CHECK(t.foreground(Vec3(3, -1.5, 0)));         // line 1, second character
    CHECK_FALSE(t.foreground(Vec3(1, -2.5, 0)));   // below the last line
    CHECK_THROWS_WITH(TextPattern(font(), {"A"}, Vec3(), Vec3(1, 0, 0), Vec3(2, 0, 0), false, 0),
                      "illegal motion vector");
    CHECK_THROWS_WITH(TextPattern(font(), {"A"}, Vec3(), Vec3(1, 0, 0), Vec3(0, -1, 0), true, 1e9),
                      "bad text spacing");
    const double nan = std::nan("");
    CHECK_THROWS_WITH(TextPattern(font(), {"A"}, Vec3(), Vec3(nan, 0, 0), Vec3(0, -1, 0), false, 0),
                      "illegal motion vector");
}
