// text_pattern.h: Radiance's polygon fonts (.fnt) and text laid out on a plane, for the text
// patterns brighttext, colortext and mixtext: is a point on a glyph (the foreground) or not.
#pragma once
#include "rtrace_core/cal/cal_files.h"
#include "rtrace_core/vec.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rt {

// A font file: per character code 1..255 a polygon on a 256x256 grid (y up). The format:
// integers separated by white space, '#' to the end of a line a comment; per glyph its code,
// its number of vertices, then x y per vertex. A glyph of no vertices is a space.
class Font {
  public:
    struct Glyph {
        std::vector<std::uint8_t> xy; // x0 y0 x1 y1 ...
        // The extent, as stock keeps it: it starts at 128 in each direction.
        int left = 128, right = 128, bottom = 128, top = 128;
        std::size_t vertices() const { return xy.size() / 2; }
    };
    // Throws rt::Error (user) "name:line: what" for a malformed file.
    static Font parse(const std::string& text, const std::string& name);
    // Finds the file on the search path; throws rt::Error (system) "cannot find font file".
    static Font load(const cal::SearchPath& path, const std::string& name);

    const Glyph* glyph(unsigned char c) const { return glyphs_[c].get(); }
    // The mean width of the glyphs that have an extent (integer, as stock).
    int mean_width() const { return mean_width_; }
    // Whether (x, y) in glyph units [0, 256) lies inside glyph g (even-odd rule, with stock's
    // half-unit offset of the test point so that no vertex lies on the test line).
    static bool inside(const Glyph& g, double x, double y);

  private:
    std::array<std::shared_ptr<const Glyph>, 256> glyphs_{};
    int mean_width_ = 0;
};

// One line of text: its characters and, per character, the advance (glyph units) from the
// previous character's origin to its own (entry 0 the indent), one more entry at the end.
struct TextLine {
    std::string text;
    std::vector<int> advance;
    int width = 0;
};

// Stock's three spacings (font.c): every character one cell of 255 (spacing 0); squeezed to the
// glyphs' extents plus cis units between them (negative spacing); or proportional, the squeezed
// line stretched so each word run gets the font's mean width plus cis per character (positive).
TextLine uniform_line(const std::string& s, const Font& f);
TextLine squeezed_line(const std::string& s, const Font& f, int cis);
TextLine proportional_line(const std::string& s, const Font& f, int cis, int min_spaces);

// Text on a plane: the anchor (upper left), the right and down motion vectors (one character
// cell and one line), the lines and the spacing (stock's optional last real argument).
class TextPattern {
  public:
    TextPattern(std::shared_ptr<const Font> font, std::vector<std::string> lines,
                const Vec3& anchor, const Vec3& right, const Vec3& down, bool has_spacing,
                double spacing);
    // Throws rt::Error (user) "illegal motion vector" for parallel or zero vectors (the
    // constructor too, and "bad text spacing" beyond +-1000).
    static void check_vectors(const Vec3& right, const Vec3& down);
    // True where p (world space) falls inside a glyph.
    bool foreground(const Vec3& p) const;
    const std::vector<TextLine>& lines() const { return lines_; }

  private:
    std::shared_ptr<const Font> font_;
    std::vector<TextLine> lines_;
    Vec3 anchor_, right_, down_; // right_, down_: the dual vectors (dot with p - anchor)
    double xscale_ = 255;        // glyph units per right step
    int width_ = 0;
};

// The lines of a text file as stock reads them (at most 511 bytes a line, '\n' removed);
// found on the search path, else rt::Error (system) "cannot find text file".
std::vector<std::string> load_text_lines(const cal::SearchPath& path, const std::string& name);

} // namespace rt
