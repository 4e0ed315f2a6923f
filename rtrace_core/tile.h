// tile.h: a tile of a picture (a rectangle of its pixels rendered by one process), the grid of
// tiles a farm splits a picture into, and the QSR_TILE= header line that says where a tile lies.
#pragma once
#include <optional>
#include <string>

namespace rt {

// Columns [x0, x1) from the left and rows [y0, y1) from the top (the order of the scanlines in
// the file). Empty (x1 <= x0): no tile, the whole picture.
struct TileRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool operator==(const TileRect& o) const {
        return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1;
    }
};

// An error in words ("" if none) when the tile does not lie inside a width x height picture.
std::string check_tile(const TileRect& t, int width, int height);

// Tile `index` (reading order, from 0) of a cols x rows grid over a width x height picture. Its
// edges fall on multiples of `align_x` columns and `align_y` rows where the picture allows (the
// renderer's chunks and bands, so that no chunk is traced by two tiles), and the tiles cover the
// picture exactly once. cols, rows >= 1 and index < cols * rows; at most width x height tiles.
TileRect grid_tile(int width, int height, int cols, int rows, int index, int align_x, int align_y);

// The header line of a tile: "QSR_TILE= x0 y0 x1 y1 width height".
std::string tile_header_line(const TileRect& t, int width, int height);
// Reads the value of a QSR_TILE= line (the text after "QSR_TILE="): the tile and the whole
// picture's size; nothing when it is malformed or the tile does not lie inside the picture.
struct TilePlace {
    TileRect rect;
    int width = 0, height = 0;
};
std::optional<TilePlace> parse_tile_header(const std::string& value);

} // namespace rt
