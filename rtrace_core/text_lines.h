// text_lines.h: a text file read line by line as Radiance's tools write them: lines numbered from
// 1, a trailing CR dropped, and a leading header (a first line such as "#?RADIANCE", up to the
// first empty line) told apart from what follows it.
#pragma once
#include <istream>
#include <string>

namespace rt {

class TextLines {
  public:
    // magic: how a first line that opens a header starts ("#?": any Radiance header).
    TextLines(std::istream& in, const char* magic) : in_(in), magic_(magic) {}
    // Reads the next line into `line`, false at the end. A header's first line is not returned.
    bool next(std::string& line);
    // Whether the line just read belongs to the leading header (its closing empty line included).
    bool in_header() const { return header_; }
    // The number of the line just read (at the end: the number of lines).
    long number() const { return n_; }

  private:
    std::istream& in_;
    const char* magic_;
    long n_ = 0;
    bool header_ = false; // the line just read is in the header
    bool open_ = false;   // the header goes on at the next line
};

} // namespace rt
