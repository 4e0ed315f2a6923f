// tile_merge.cpp: checking a set of tiles and assembling them losslessly (see tile_merge.h).
#include "rtrace_core/tile_merge.h"

#include "rtrace_core/error.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace rt {
namespace {

// "NAME= value" lines (Radiance's header variables); the others are command lines.
std::string var_of(const std::string& line) {
    size_t i = 0;
    while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_'))
        ++i;
    return i > 0 && i < line.size() && line[i] == '=' ? line.substr(0, i) : "";
}

// Header variables that differ from tile to tile of one render: a selective tile's count of
// samples (summed in the merge) and its RENDER_STATS= (its own rays and time: left out).
bool per_tile_var(const std::string& var) {
    return var == "SAMPLED_PIXELS" || var == "TRACED_PIXELS" || var == "SAMPLED_FRACTION" ||
           var == "RENDER_STATS";
}

// The header lines that must agree between the tiles of one render.
std::vector<std::string> invariant_lines(const PictureHeader& h) {
    std::vector<std::string> out;
    for (const std::string& line : h.lines)
        if (std::string l = tile_invariant_line(line); !l.empty()) out.push_back(l);
    return out;
}

std::string rect_text(const TileRect& r) {
    return std::to_string(r.x0) + " " + std::to_string(r.y0) + " " + std::to_string(r.x1) + " " +
           std::to_string(r.y1);
}

std::string size_text(int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

// Reads one tile's header and every scanline (truncated or corrupt data is an error).
TileFile read_tile(const std::string& path) {
    std::ifstream in;
    open_picture_file(in, path);
    PictureReader rd(in, path);
    TileFile t{path, {}, rd.header()};
    const std::optional<std::string> v = t.header.get("QSR_TILE");
    if (!v) throw user_error(path + ": no QSR_TILE= line: not a tile of qsrpict -pr");
    const std::optional<TilePlace> p = parse_tile_header(*v);
    if (!p)
        throw user_error(path + ": bad QSR_TILE= line \"" + *v + "\" (x0 y0 x1 y1 width height)");
    t.place = *p;
    if (rd.width() != p->rect.width() || rd.height() != p->rect.height())
        throw user_error(path + ": " + size_text(rd.width(), rd.height()) +
                         " pixels, but its QSR_TILE= is " + rect_text(p->rect) + " (" +
                         size_text(p->rect.width(), p->rect.height()) + ")");
    std::vector<uint8_t> row(4 * static_cast<size_t>(rd.width()));
    while (rd.read_row_rgbe(row.data())) {
    }
    if (rd.rows_read() < rd.height())
        throw user_error(path + ": truncated picture: " + std::to_string(rd.rows_read()) + " of " +
                         std::to_string(rd.height()) + " scanlines");
    return t;
}

bool overlap(const TileRect& a, const TileRect& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// The first pixel in reading order that no tile covers (the tiles do not overlap and cover
// fewer pixels than the picture has, so there is one).
std::pair<int, int> first_hole(const std::vector<TileFile>& tiles, int width, int height) {
    std::vector<int> rows{0};
    for (const TileFile& t : tiles)
        rows.push_back(t.place.rect.y1);
    std::sort(rows.begin(), rows.end());
    for (int y : rows) {
        if (y >= height) break;
        std::vector<std::pair<int, int>> spans;
        for (const TileFile& t : tiles)
            if (t.place.rect.y0 <= y && y < t.place.rect.y1)
                spans.push_back({t.place.rect.x0, t.place.rect.x1});
        std::sort(spans.begin(), spans.end());
        int x = 0;
        for (auto& s : spans) {
            if (s.first > x) break;
            x = std::max(x, s.second);
        }
        if (x < width) return {x, y};
    }
    return {0, height};
}

} // namespace

std::string tile_invariant_line(const std::string& line) {
    const std::string var = var_of(line);
    if (var == "QSR_TILE" || var == "CAPDATE" || var == "GMT" || per_tile_var(var)) return "";
    if (!var.empty()) return line;
    // A command line: its words, less the options that differ between tiles.
    static const std::map<std::string, int> drop = {{"-pr", 4}, {"-pT", 3}, {"-o", 1},
                                                    {"-n", 1},  {"-t", 1},  {"-e", 1}};
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string w; in >> w;)
        words.push_back(w);
    std::string out;
    for (size_t i = 0; i < words.size(); ++i) {
        if (i > 0) {
            auto d = drop.find(words[i]);
            if (d != drop.end()) {
                i += static_cast<size_t>(d->second);
                continue;
            }
        }
        out += (out.empty() ? "" : " ") + words[i];
    }
    return out;
}

TileSet check_tiles(const std::vector<std::string>& paths) {
    if (paths.empty()) throw user_error("no tiles given");
    TileSet set;
    for (const std::string& p : paths)
        set.tiles.push_back(read_tile(p));
    const TileFile& first = set.tiles.front();
    set.width = first.place.width;
    set.height = first.place.height;
    const std::vector<std::string> want = invariant_lines(first.header);
    uint64_t area = 0;
    for (size_t i = 0; i < set.tiles.size(); ++i) {
        const TileFile& t = set.tiles[i];
        if (t.place.width != set.width || t.place.height != set.height)
            throw user_error(t.path + ": a tile of a " + size_text(t.place.width, t.place.height) +
                             " picture, " + first.path + " of a " +
                             size_text(set.width, set.height) + " one");
        const std::vector<std::string> have = invariant_lines(t.header);
        for (size_t k = 0; k < std::max(have.size(), want.size()); ++k) {
            const std::string h = k < have.size() ? have[k] : "(nothing)",
                              w = k < want.size() ? want[k] : "(nothing)";
            if (h != w)
                throw user_error(t.path + ": not a tile of the same render as " + first.path +
                                 ": header line \"" + h + "\" where " + first.path + " has \"" + w +
                                 "\"");
        }
        for (size_t j = 0; j < i; ++j) {
            const TileFile& u = set.tiles[j];
            if (t.place.rect == u.place.rect)
                throw user_error(
                    t.path + (t.path == u.path ? ": given twice" : ": the same tile as " + u.path) +
                    " (" + rect_text(t.place.rect) + " twice)");
            if (overlap(t.place.rect, u.place.rect))
                throw user_error(t.path + ": tile " + rect_text(t.place.rect) + " overlaps " +
                                 u.path + "'s " + rect_text(u.place.rect));
        }
        area += static_cast<uint64_t>(t.place.rect.width()) * t.place.rect.height();
    }
    const uint64_t all = static_cast<uint64_t>(set.width) * set.height;
    if (area < all) {
        const auto [x, y] = first_hole(set.tiles, set.width, set.height);
        throw user_error("a tile is missing: pixel (" + std::to_string(x) + ", " +
                         std::to_string(y) + ") of the " + size_text(set.width, set.height) +
                         " picture is in none of the " + std::to_string(set.tiles.size()) +
                         " tiles (" + std::to_string(all - area) + " pixels in none)");
    }
    std::stable_sort(set.tiles.begin(), set.tiles.end(), [](const TileFile& a, const TileFile& b) {
        return a.place.rect.y0 != b.place.rect.y0 ? a.place.rect.y0 < b.place.rect.y0
                                                  : a.place.rect.x0 < b.place.rect.x0;
    });
    const TileFile& top = set.tiles.front();
    for (const std::string& line : top.header.lines) {
        const std::string var = var_of(line);
        if (var == "QSR_TILE" || per_tile_var(var)) continue;
        set.header.lines.push_back(var.empty() ? tile_invariant_line(line) : line);
    }
    // A selective render's tiles: the whole picture's count is the sum of theirs.
    for (const char* var : {"SAMPLED_PIXELS", "TRACED_PIXELS"}) {
        if (!top.header.get(var)) continue;
        uint64_t n = 0;
        for (const TileFile& t : set.tiles) {
            const std::optional<std::string> v = t.header.get(var);
            char* end = nullptr;
            const unsigned long long k = v ? std::strtoull(v->c_str(), &end, 10) : 0;
            if (!v || end == v->c_str())
                throw user_error(t.path + ": no number in its " + var + "= line");
            n += k;
        }
        set.header.lines.push_back(std::string(var) + "= " + std::to_string(n));
        char b[64];
        std::snprintf(b, sizeof b, "SAMPLED_FRACTION= %.4f", static_cast<double>(n) / static_cast<double>(all));
        set.header.lines.push_back(b);
    }
    set.header.format = top.header.format;
    return set;
}

void write_merged(const TileSet& set, const std::string& command, std::ostream& out) {
    PictureHeader h = set.header;
    h.lines.push_back(command);
    PictureWriter writer(out, h, set.width, set.height);
    struct Open {
        std::ifstream in;
        std::unique_ptr<PictureReader> rd;
        const TileFile* tile = nullptr;
    };
    std::vector<std::unique_ptr<Open>> open; // the tiles across the current row
    std::vector<uint8_t> row(4 * static_cast<size_t>(set.width)), part;
    size_t next = 0;
    for (int y = 0; y < set.height; ++y) {
        open.erase(std::remove_if(open.begin(), open.end(),
                                  [&](auto& o) { return o->tile->place.rect.y1 <= y; }),
                   open.end());
        for (; next < set.tiles.size() && set.tiles[next].place.rect.y0 == y; ++next) {
            auto o = std::make_unique<Open>();
            o->tile = &set.tiles[next];
            open_picture_file(o->in, o->tile->path);
            o->rd = std::make_unique<PictureReader>(o->in, o->tile->path);
            open.push_back(std::move(o));
        }
        for (auto& o : open) {
            const TileRect& r = o->tile->place.rect;
            part.resize(4 * static_cast<size_t>(r.width()));
            if (!o->rd->read_row_rgbe(part.data()))
                throw user_error(o->tile->path + ": changed while it was merged (scanline " +
                                 std::to_string(y - r.y0) + " missing)");
            std::memcpy(&row[4 * static_cast<size_t>(r.x0)], part.data(), part.size());
        }
        writer.write_row_rgbe(row.data());
    }
}

} // namespace rt
