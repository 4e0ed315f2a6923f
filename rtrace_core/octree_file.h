// octree_file.h: reading octrees made by stock oconv, frozen (objects stored after the tree) or
// not (the scene files named in the octree are read again), as the scene records stock renders.
#pragma once
#include "rtrace_core/octree_order.h"
#include "rtrace_core/scene_lexer.h"

#include <string>

namespace rt {

// True when the file starts with a Radiance binary header ("#?RADIANCE" ... FORMAT=), which a
// scene file never does; read_octree then says whether it is an octree.
bool is_octree_file(const std::string& path);

// Reads an octree file and passes on, in stock's order, the records stock would render: every
// modifier and the surfaces held in the tree (distant sources, never in a tree, too). An
// unfrozen octree's scene files are read as named (relative to the current folder, as stock
// does) or, failing that, relative to the octree's folder. Each record carries its object
// number; `tree`, when given, gets the octree's tree. Throws rt::Error "file: what".
void read_octree(const std::string& path, const LexOptions& lex, const RecordSink& sink,
                 OctreeOrder* tree = nullptr);
// The same from the file's bytes (fuzzing, tests); `name` is used in errors and for finding the
// scene files of an unfrozen octree (`scene_files` false: an unfrozen octree is an error).
void read_octree_data(std::string data, const std::string& name, const LexOptions& lex,
                      const RecordSink& sink, bool scene_files = true,
                      OctreeOrder* tree = nullptr);

// Radiance's octree magic number (oconv writes OCTMAGIC + the size of an object index).
constexpr int kOctreeMagic = 4 * 8 + 251;

} // namespace rt
