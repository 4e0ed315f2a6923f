// text_lines_test.cpp: text read line by line with an optional Radiance header.
#include "rtrace_core/text_lines.h"

#include <catch2/catch.hpp>

#include <sstream>
#include <vector>

namespace {

struct Line {
    std::string text;
    long number;
    bool header;
    bool operator==(const Line& o) const { return text == o.text && number == o.number && header == o.header; }
};

std::vector<Line> read_all(const std::string& text, const char* magic) {
    std::istringstream in(text);
    rt::TextLines lines(in, magic);
    std::vector<Line> out;
    for (std::string line; lines.next(line);) out.push_back({line, lines.number(), lines.in_header()});
    REQUIRE_FALSE(lines.in_header());
    REQUIRE(lines.number() == (out.empty() ? 0 : out.back().number));
    return out;
}

} // namespace

TEST_CASE("text lines: numbered, CR dropped, a leading header told apart", "[text_lines]") {
    REQUIRE(read_all("a\r\n\nb", "#?") == std::vector<Line>{{"a", 1, false}, {"", 2, false}, {"b", 3, false}});
    // The magic line is not returned; the header runs to its empty line, which belongs to it.
    REQUIRE(read_all("#?RADIANCE\r\nFORMAT=ascii\n\n1 2 3\n\n", "#?RADIANCE") ==
            std::vector<Line>{{"FORMAT=ascii", 2, true}, {"", 3, true}, {"1 2 3", 4, false}, {"", 5, false}});
    // Only the first line can open a header, and only with the magic asked for.
    REQUIRE(read_all("x\n#?RADIANCE\n\n", "#?") ==
            std::vector<Line>{{"x", 1, false}, {"#?RADIANCE", 2, false}, {"", 3, false}});
    REQUIRE(read_all("#?VIEW\nVIEW= -vp 1 2 3\n", "#?RADIANCE") ==
            std::vector<Line>{{"#?VIEW", 1, false}, {"VIEW= -vp 1 2 3", 2, false}});
    REQUIRE(read_all("#?RADIANCE\nA=1\n", "#?") == std::vector<Line>{{"A=1", 2, true}});
    REQUIRE(read_all("", "#?").empty());
}
