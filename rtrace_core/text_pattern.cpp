// text_pattern.cpp: reading polygon fonts, laying text out in stock's three spacings (font.c's
// arithmetic, so glyph edges fall where stock's do) and finding whether a point is on a glyph.
#include "rtrace_core/text_pattern.h"

#include "rtrace_core/error.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace rt {

namespace {

// The integers of a font file, with the line each starts on.
class FontTokens {
  public:
    FontTokens(const std::string& text, std::string name) : s_(text), name_(std::move(name)) {}
    // False at the end of the file; throws for a word that is not an integer.
    bool next(long& v) {
        for (;;) {
            while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
                if (s_[i_++] == '\n') ++line_;
            if (i_ < s_.size() && s_[i_] == '#') {
                while (i_ < s_.size() && s_[i_] != '\n')
                    ++i_;
                continue;
            }
            break;
        }
        if (i_ >= s_.size()) return false;
        word_line_ = line_;
        std::size_t b = i_;
        while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) && s_[i_] != '#')
            ++i_;
        std::string w = s_.substr(b, i_ - b);
        std::size_t d = (w[0] == '-' || w[0] == '+') ? 1 : 0;
        bool ok = w.size() > d && w.size() < 12;
        for (std::size_t k = d; ok && k < w.size(); ++k)
            ok = std::isdigit(static_cast<unsigned char>(w[k])) != 0;
        if (!ok) fail("non-integer \"" + w + "\"");
        v = std::strtol(w.c_str(), nullptr, 10);
        return true;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw user_error(name_, word_line_, what);
    }

  private:
    const std::string& s_;
    std::string name_;
    std::size_t i_ = 0;
    int line_ = 1, word_line_ = 1; // where the scan is, where the last word began
};

} // namespace

Font Font::parse(const std::string& text, const std::string& name) {
    Font f;
    FontTokens tok(text, name);
    long code = 0, n = 0, sum_width = 0, counted = 0;
    while (tok.next(code)) {
        if (code < 1 || code > 255) tok.fail("illegal character code " + std::to_string(code));
        if (f.glyphs_[code]) tok.fail("duplicate character " + std::to_string(code));
        if (!tok.next(n)) tok.fail("missing vertex count for character " + std::to_string(code));
        if (n < 0 || n > 32000)
            tok.fail("bad number of vertices (" + std::to_string(n) + ") for character " +
                     std::to_string(code));
        auto g = std::make_shared<Glyph>();
        for (long k = 0; k < 2 * n; ++k) {
            long v = 0;
            if (!tok.next(v) || v < 0 || v > 255)
                tok.fail("bad vertex for character " + std::to_string(code));
            g->xy.push_back(static_cast<std::uint8_t>(v));
            int iv = static_cast<int>(v);
            if (k % 2 == 0) {
                g->left = std::min(g->left, iv);
                g->right = std::max(g->right, iv);
            } else {
                g->bottom = std::min(g->bottom, iv);
                g->top = std::max(g->top, iv);
            }
        }
        if (g->right > g->left && g->top > g->bottom) {
            ++counted;
            sum_width += g->right - g->left;
        }
        f.glyphs_[code] = std::move(g);
    }
    if (counted) f.mean_width_ = static_cast<int>(sum_width / counted);
    return f;
}

Font Font::load(const cal::SearchPath& path, const std::string& name) {
    std::string p = path.find(name);
    if (p.empty()) throw Error(ErrorKind::System, "cannot find font file \"" + name + "\"");
    return parse(cal::read_text_file(p), p);
}

bool Font::inside(const Glyph& g, double x, double y) {
    int xi = static_cast<int>(x), yi = static_cast<int>(y);
    if (g.left > xi || g.right <= xi || g.bottom > yi || g.top <= yi) return false;
    // The grid point's centre decides which side of it a vertex is (twice the units, plus one);
    // an edge that passes between the centre and x is decided exactly.
    const int xc = 2 * xi + 1, yc = 2 * yi + 1;
    const std::size_t n = g.vertices();
    int crossings = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint8_t* p0 = &g.xy[2 * ((k + n - 1) % n)];
        const std::uint8_t* p1 = &g.xy[2 * k];
        if ((2 * p0[1] > yc) == (2 * p1[1] > yc)) continue; // the edge does not span the row
        bool r0 = 2 * p0[0] > xc, r1 = 2 * p1[0] > xc;
        if (r0 && r1) {
            ++crossings;
        } else if (r0 || r1) {
            bool up = p1[1] > p0[1];
            bool left_of = (p0[1] - y) * (p1[0] - x) > (p0[0] - x) * (p1[1] - y);
            crossings += up != left_of;
        }
    }
    return crossings & 1;
}

TextLine uniform_line(const std::string& s, const Font& f) {
    TextLine l;
    l.text = s;
    l.advance.push_back(0);
    for (unsigned char c : s) {
        int a = f.glyph(c) ? 255 : 0;
        l.advance.push_back(a);
        l.width += a;
    }
    return l;
}

// Squeezed: each glyph from its left edge to its right plus cis between glyphs (half before the
// first, half after the last); a space advances by the mean width; unknown characters take none.
TextLine squeezed_line(const std::string& s, const Font& f, int cis) {
    TextLine l;
    l.text = s;
    std::vector<int>& a = l.advance;
    a.assign(s.size() + 1, 0);
    std::size_t t = 0, k = 0;
    auto next_glyph = [&](bool count) -> const Font::Glyph* {
        while (t < s.size()) {
            if (const Font::Glyph* g = f.glyph(static_cast<unsigned char>(s[t++]))) return g;
            if (count) l.width += a[k];
            a[++k] = 0;
        }
        return nullptr;
    };
    // Leading characters without glyphs take no room.
    const Font::Glyph* g = nullptr;
    while (t < s.size() && !(g = f.glyph(static_cast<unsigned char>(s[t++]))))
        a[k++] = 0;
    const int half = cis / 2;
    a[k] = half;
    while (g) {
        if (g->vertices()) {
            a[k] += half - g->left;
            l.width += a[k];
            a[++k] = g->right + half;
        } else {
            l.width += a[k];
            a[++k] = f.mean_width();
        }
        g = next_glyph(true);
    }
    a[k] += half;
    l.width += a[k];
    return l;
}

// Proportional: the squeezed line, then each run (a glyph and the spaces after it, a run ending
// after more than min_spaces of them) stretched to (mean width + cis) per character, the
// difference shared out over the run's advances.
TextLine proportional_line(const std::string& s, const Font& f, int cis, int min_spaces) {
    TextLine l = squeezed_line(s, f, cis);
    std::vector<int>& a = l.advance;
    int width = a[0];
    std::size_t k = 1, t = 0;
    auto glyph_at = [&](std::size_t i) {
        return i < s.size() ? f.glyph(static_cast<unsigned char>(s[i])) : nullptr;
    };
    while (t < s.size()) {
        int len = 0, alen = 0;
        std::size_t nk = k, end = t, tab = t;
        for (; end < s.size(); end = tab) {
            tab = end + 1;
            alen += a[nk++];
            if (glyph_at(end)) {
                for (const Font::Glyph* g; (g = glyph_at(tab)) && g->vertices() == 0; ++tab)
                    alen += a[nk++];
                len += static_cast<int>(tab - end);
            }
            if (min_spaces && static_cast<int>(tab - end) > min_spaces) break;
        }
        len *= f.mean_width() + cis;
        width += len;
        len -= alen;
        for (; k < nk; ++k) {
            int share = len / static_cast<int>(nk - k);
            a[k] += share;
            len -= share;
        }
        t = tab;
    }
    l.width = width;
    return l;
}

void TextPattern::check_vectors(const Vec3& right, const Vec3& down) {
    Vec3 dxr = cross(down, right);
    double d = length2(cross(dxr, down));
    if (!(d > 1e-24) || !(length2(cross(right, dxr)) > 0)) // parallel, zero or NaN
        throw Error(ErrorKind::User, "illegal motion vector");
}

TextPattern::TextPattern(std::shared_ptr<const Font> font, std::vector<std::string> lines,
                         const Vec3& anchor, const Vec3& right, const Vec3& down, bool has_spacing,
                         double spacing)
    : font_(std::move(font)), anchor_(anchor) {
    check_vectors(right, down);
    // The dual vectors: dot(p - anchor, right_) counts character cells along `right`, and
    // dot(p - anchor, down_) lines along `down`, whatever the angle between them.
    Vec3 dxr = cross(down, right);
    right_ = cross(dxr, down);
    right_ = right_ * (dot(down, down) / length2(right_));
    down_ = cross(right, dxr);
    down_ = down_ * (dot(right, right) / length2(down_));
    if (!(std::fabs(spacing) <= 1000)) // stock's arithmetic is in integers
        throw Error(ErrorKind::User, "bad text spacing");
    const int cis = static_cast<int>(spacing * 255.0);
    if (has_spacing) xscale_ = font_->mean_width() + 255.0 * std::fabs(spacing);
    for (const std::string& s : lines) {
        TextLine l = cis < 0   ? squeezed_line(s, *font_, -cis)
                     : cis > 0 ? proportional_line(s, *font_, cis, 3)
                               : uniform_line(s, *font_);
        width_ = std::max(width_, l.width);
        lines_.push_back(std::move(l));
    }
}

bool TextPattern::foreground(const Vec3& p) const {
    Vec3 v = p - anchor_;
    double x = dot(v, right_) * xscale_;
    double y = dot(v, down_);
    if (!(x >= 0) || !(y >= 0)) return false; // NaN too
    // Both are below 2^31 where they matter: a point that far out is past every line.
    if (x >= 2147483647.0 || y >= static_cast<double>(lines_.size())) return false;
    int h = static_cast<int>(x);
    int row = static_cast<int>(y);
    x -= h;
    y = ((row + 1) - y) * 255.0; // glyph units, up from the line's bottom
    const TextLine& l = lines_[static_cast<std::size_t>(row)];
    if (h >= l.width) return false;
    for (std::size_t i = 0; i < l.advance.size() && (h -= l.advance[i]) >= 0; ++i)
        if (h < 255 && i < l.text.size())
            if (const Font::Glyph* g = font_->glyph(static_cast<unsigned char>(l.text[i])))
                if (Font::inside(*g, h + x, y)) return true;
    return false;
}

std::vector<std::string> load_text_lines(const cal::SearchPath& path, const std::string& name) {
    std::string p = path.find(name);
    if (p.empty()) throw Error(ErrorKind::System, "cannot find text file \"" + name + "\"");
    std::string text = cal::read_text_file(p);
    std::vector<std::string> lines;
    std::size_t i = 0;
    while (i < text.size()) {
        std::size_t e = text.find('\n', i);
        std::size_t stop = e == std::string::npos ? text.size() : e;
        std::size_t len = std::min<std::size_t>(stop - i, 511); // fgets' buffer of 512
        bool whole = len == stop - i;
        lines.push_back(text.substr(i, len));
        i += len;
        if (whole && e != std::string::npos) ++i;
    }
    return lines;
}

} // namespace rt
