// binary_io.h: Radiance's portable binary input (headers, big-endian integers, 5-byte reals,
// null-terminated strings) and the object list that frozen octrees and compiled meshes carry.
#pragma once
#include "rtrace_core/scene_lexer.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rt {

// Reads a file held in memory. Every problem is a user error "name: what" (a truncated file
// says `truncated`, e.g. "truncated octree").
class BinReader {
  public:
    BinReader(std::string data, std::string name, std::string truncated)
        : data_(std::move(data)), name_(std::move(name)), truncated_(std::move(truncated)) {}
    // A Radiance header ("#?RADIANCE" ... blank line): its lines without the newline; `ok` false
    // when the data does not start like one (nothing is consumed then).
    std::vector<std::string> header(bool& ok);
    int byte();                  // one unsigned byte
    // size-byte big-endian integer, sign-extended (portio getint); inline: meshes read millions
    int64_t integer(int size) {
        if (pos_ + static_cast<size_t>(size) > data_.size()) fail(truncated_);
        const unsigned char* p = reinterpret_cast<const unsigned char*>(data_.data()) + pos_;
        uint64_t r = p[0];
        if (r & 0x80) r |= ~uint64_t(0xff); // sign-extend from the first byte
        for (int i = 1; i < size; ++i)
            r = (r << 8) | p[i];
        pos_ += static_cast<size_t>(size);
        return static_cast<int64_t>(r);
    }
    double real();               // 4-byte mantissa + 1-byte exponent (portio getflt)
    std::string str();           // null-terminated string
    bool at_end() const { return pos_ >= data_.size(); }
    size_t pos() const { return pos_; }
    size_t size() const { return data_.size(); }
    [[noreturn]] void fail(const std::string& what) const;
    const std::string& name() const { return name_; }

  private:
    std::string data_, name_, truncated_;
    size_t pos_ = 0;
};

// Reads a whole file; a file that cannot be read is a system error naming `what` ("octree").
std::string read_binary_file(const std::string& path, const std::string& what);
// The value of the header's FORMAT= line, "" when there is none.
std::string header_format(const std::vector<std::string>& header);

// The object list of a frozen octree or a mesh (sceneio's readscene): a type-name table, then
// records until the terminator. Modifiers are object indices (objsize bytes) into this list;
// each record is given its modifier's name. `loc.line` is the object's number (from 1).
std::vector<RawRecord> read_binary_objects(BinReader& in, int objsize);

// Formats a real for RawRecord::rarg_text so that it reads back exactly.
std::string real_text(double v);

// The object indices held in an octree's full nodes (oconv's pre-order: 0 empty, 1 a set of
// objects, 2 eight children), read without recursion; `what` names the tree in errors.
std::vector<int64_t> read_octree_tree(BinReader& in, int objsize, const std::string& what);

} // namespace rt
