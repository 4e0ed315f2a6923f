// tile.cpp: tiles, their grid and their header line (see tile.h).
#include "rtrace_core/tile.h"

#include "rtrace_core/args.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace rt {

std::string check_tile(const TileRect& t, int width, int height) {
    if (t.x0 < 0 || t.y0 < 0 || t.x1 > width || t.y1 > height || t.empty())
        return "tile " + std::to_string(t.x0) + " " + std::to_string(t.y0) + " " +
               std::to_string(t.x1) + " " + std::to_string(t.y1) +
               " is not a rectangle inside the " + std::to_string(width) + "x" +
               std::to_string(height) +
               " picture (x0 y0 x1 y1: columns x0..x1-1, rows y0..y1-1 from the top)";
    return "";
}

namespace {

// Edge i of n over [0, size): the even split, moved to the nearest multiple of align.
int edge(int size, int n, int i, int align) {
    const long even = static_cast<long>(size) * i / n;
    if (i == 0 || i == n || align <= 1) return static_cast<int>(even);
    return static_cast<int>((even + align / 2) / align * align);
}

// Whether the snapped edges of n over size increase strictly (else the even split is used).
bool snaps(int size, int n, int align) {
    for (int i = 1; i <= n; ++i)
        if (edge(size, n, i, align) <= edge(size, n, i - 1, align)) return false;
    return true;
}

} // namespace

TileRect grid_tile(int width, int height, int cols, int rows, int index, int align_x, int align_y) {
    const int c = index % cols, r = index / cols;
    const int ax = snaps(width, cols, align_x) ? align_x : 1,
              ay = snaps(height, rows, align_y) ? align_y : 1;
    return TileRect{edge(width, cols, c, ax), edge(height, rows, r, ay),
                    edge(width, cols, c + 1, ax), edge(height, rows, r + 1, ay)};
}

std::string tile_header_line(const TileRect& t, int width, int height) {
    return "QSR_TILE= " + std::to_string(t.x0) + " " + std::to_string(t.y0) + " " +
           std::to_string(t.x1) + " " + std::to_string(t.y1) + " " + std::to_string(width) + " " +
           std::to_string(height);
}

std::optional<TilePlace> parse_tile_header(const std::string& value) {
    std::istringstream in(value);
    std::vector<std::string> words;
    for (std::string w; in >> w;)
        words.push_back(w);
    if (words.size() != 6) return std::nullopt;
    int v[6];
    for (int i = 0; i < 6; ++i) {
        const std::optional<long> n = parse_int(words[static_cast<size_t>(i)], 0, 1 << 20);
        if (!n) return std::nullopt;
        v[i] = static_cast<int>(*n);
    }
    TilePlace p{TileRect{v[0], v[1], v[2], v[3]}, v[4], v[5]};
    if (!check_tile(p.rect, p.width, p.height).empty()) return std::nullopt;
    return p;
}

} // namespace rt
