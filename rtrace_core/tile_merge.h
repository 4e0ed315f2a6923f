// tile_merge.h: tiles of one render (qsrpict -pr, each with its QSR_TILE= line) assembled into
// the whole picture, byte for byte: every tile is checked first (one render's, the same picture
// size and header, no pixel missing or twice, none truncated), so that a bad set writes nothing.
#pragma once
#include "rtrace_core/picture.h"
#include "rtrace_core/tile.h"

#include <ostream>
#include <string>
#include <vector>

namespace rt {

struct TileFile {
    std::string path;
    TilePlace place;
    PictureHeader header;
};

// The tiles, checked and in reading order (by first row, then first column), with the header of
// the whole picture: the first tile's, without its QSR_TILE= line and with the tile options
// (-pr, -pT) and the per-process ones (-o, -n, -t, -e) left out of its command line.
struct TileSet {
    std::vector<TileFile> tiles;
    int width = 0, height = 0;
    PictureHeader header;
};

// Reads and checks every tile, all its scanlines included. Throws rt::Error (User) naming the
// file and what is wrong: not a tile, of another render (a header line that differs, named),
// of another picture size, a pixel in two tiles, a pixel in none (a tile missing), truncated or
// corrupt; (System) where a file cannot be read.
TileSet check_tiles(const std::vector<std::string>& paths);

// Writes the whole picture: the set's header with `command` appended (the merge's own command
// line, as Radiance's filters do), then every row, each tile's RGBE bytes as they are. Reads at
// most the tiles across one row at a time.
void write_merged(const TileSet& set, const std::string& command, std::ostream& out);

// A header line without what differs between the tiles of one render: "" for QSR_TILE=, CAPDATE=
// and GMT= lines, and a command line without -pr, -pT, -o, -n, -t and -e and their values.
std::string tile_invariant_line(const std::string& line);

} // namespace rt
