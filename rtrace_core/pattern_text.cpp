// pattern_text.cpp: reading brighttext, colortext and mixtext records as stock's text.c reads
// them: the font, the text (the words that follow, else a text file), then the anchor, the right
// and down vectors, the colours (or, for mixtext, the two modifiers) and the optional spacing.
#include "rtrace_core/error.h"
#include "rtrace_core/pattern_mods.h"
#include "rtrace_core/text_pattern.h"

namespace rt {

void PatternSet::read_text(PatternModifier& m, const RawRecord& r) {
    const bool mixtext = r.type == "mixtext";
    const std::size_t font_at = mixtext ? 2 : 0, text_at = font_at + 1;
    const std::size_t nreal = r.type == "brighttext" ? 11 : r.type == "colortext" ? 15 : 9;
    const auto& s = r.sargs;
    const auto& a = r.rargs;
    if (s.size() < text_at + 1)
        throw Error(ErrorKind::User, "wrong number of string arguments (" +
                                         std::to_string(s.size()) + ", expected at least " +
                                         std::to_string(text_at + 1) + ")");
    if (a.size() < nreal)
        throw Error(ErrorKind::User, "wrong number of real arguments (" + std::to_string(a.size()) +
                                         ", expected at least " + std::to_string(nreal) + ")");
    Vec3 anchor(a[0], a[1], a[2]), right(a[3], a[4], a[5]), down(a[6], a[7], a[8]);
    TextPattern::check_vectors(right, down);
    std::vector<std::string> lines;
    if (s.size() > text_at + 1) { // the text itself, its words joined by single spaces
        std::string line;
        for (std::size_t i = text_at + 1; i < s.size(); ++i)
            line += (i > text_at + 1 ? " " : "") + s[i];
        lines.push_back(line);
    } else {
        lines = load_text_lines(files_.path(), s[text_at]);
    }
    auto f = fonts_.find(s[font_at]);
    if (f == fonts_.end())
        f = fonts_
                .emplace(s[font_at],
                         std::make_shared<const Font>(Font::load(files_.path(), s[font_at])))
                .first;
    const bool spaced = a.size() > nreal;
    m.text = std::make_shared<const TextPattern>(f->second, std::move(lines), anchor, right, down,
                                                 spaced, spaced ? a[nreal] : 0.0);
    m.kind = mixtext ? PatternModifier::Kind::MixText : PatternModifier::Kind::Text;
    if (r.type == "brighttext") {
        m.fore_color = Color(a[9], a[9], a[9]);
        m.back_color = Color(a[10], a[10], a[10]);
    } else if (r.type == "colortext") {
        m.fore_color = Color(a[9], a[10], a[11]);
        m.back_color = Color(a[12], a[13], a[14]);
    }
}

} // namespace rt
