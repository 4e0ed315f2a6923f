// tile_test.cpp: tiles (rt/tile.h) and their merge (rt/tile_merge.h): the grid covers a picture
// exactly once with edges on the chunks where it can, QSR_TILE= lines round-trip and bad ones are
// refused, a tile renders the whole render's pixels in memory too (FrameRenderer with a region),
// and the header lines that may differ between tiles are the per-process ones alone.
#include "rtrace_core/frame.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/tile.h"
#include "rtrace_core/tile_merge.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <vector>

using namespace rt;

namespace {

// How many tiles of the grid cover each pixel.
std::vector<int> coverage(int w, int h, int cols, int rows, int ax, int ay) {
    std::vector<int> n(static_cast<size_t>(w) * h, 0);
    for (int i = 0; i < cols * rows; ++i) {
        const TileRect t = grid_tile(w, h, cols, rows, i, ax, ay);
        REQUIRE(check_tile(t, w, h).empty());
        for (int y = t.y0; y < t.y1; ++y)
            for (int x = t.x0; x < t.x1; ++x)
                ++n[static_cast<size_t>(y) * w + x];
    }
    return n;
}

} // namespace

TEST_CASE("grid tiles cover the picture once, edges on the chunks where they can") {
    for (auto [w, h, cols, rows] : std::vector<std::array<int, 4>>{{128, 128, 4, 4},
                                                                   {512, 384, 8, 3},
                                                                   {100, 37, 3, 5},
                                                                   {7, 5, 7, 5},
                                                                   {4096, 4096, 8, 8}}) {
        const std::vector<int> n = coverage(w, h, cols, rows, 32, 4);
        CHECK(std::count(n.begin(), n.end(), 1) == static_cast<long>(n.size()));
    }
    // 512 across in 16 columns of 32: every edge a chunk edge; 16 rows of 32 are band edges.
    for (int i = 0; i < 256; ++i) {
        const TileRect t = grid_tile(512, 512, 16, 16, i, 32, 4);
        CHECK(t.x0 % 32 == 0);
        CHECK(t.y0 % 4 == 0);
    }
    // 100 across in 3: 33 and 66 snap to 32 and 64.
    CHECK(grid_tile(100, 100, 3, 1, 1, 32, 4) == TileRect{32, 0, 64, 100});
    // Too narrow to snap (7 columns of 1): the even split.
    CHECK(grid_tile(7, 5, 7, 5, 8, 32, 4) == TileRect{1, 1, 2, 2});
}

TEST_CASE("QSR_TILE= lines round-trip; bad ones are refused") {
    const TileRect t{32, 0, 64, 32};
    const std::string line = tile_header_line(t, 128, 96);
    CHECK(line == "QSR_TILE= 32 0 64 32 128 96");
    const std::optional<TilePlace> p = parse_tile_header(line.substr(9));
    REQUIRE(p);
    CHECK(p->rect == t);
    CHECK(p->width == 128);
    CHECK(p->height == 96);
    for (const char* bad :
         {"", "32 0 64 32 128", "32 0 64 32 128 96 1", "32 0 64 x 128 96", "64 0 32 32 128 96",
          "32 0 129 32 128 96", "-1 0 4 4 8 8", "0 0 0 4 8 8"})
        CHECK_FALSE(parse_tile_header(bad));
    CHECK(check_tile(TileRect{0, 0, 9, 4}, 8, 8) ==
          "tile 0 0 9 4 is not a rectangle inside the 8x8 picture (x0 y0 x1 y1: columns x0..x1-1, "
          "rows y0..y1-1 "
          "from the top)");
}

TEST_CASE("the lines tiles of one render may differ in") {
    CHECK(tile_invariant_line("QSR_TILE= 0 0 8 8 16 16").empty());
    CHECK(tile_invariant_line("CAPDATE= 2026:12:22 04:00:00").empty());
    CHECK(tile_invariant_line("GMT= 2026:12:22 04:00:00").empty());
    CHECK(tile_invariant_line("VIEW= -vtv -vp 0 0 0") == "VIEW= -vtv -vp 0 0 0");
    CHECK(tile_invariant_line(
              "qsrpict -vf v.vf -pr 0 0 8 8 -ab 1 -n 2 -o t.hdr -t 5 -e log -pT 2 2 1 -x 16") ==
          "qsrpict -vf v.vf -ab 1 -x 16");
    // The tool's own name is never taken for an option.
    CHECK(tile_invariant_line("-o x") == "-o x");
}

TEST_CASE("a tile's pixels are the whole render's, every -ps, every thread count") {
    const Scene scene = read_scene_text("void plastic w 0 0 5 .5 .5 .5 0 0\n"
                                        "void light l 0 0 3 20 20 20\n"
                                        "w sphere ball 0 0 4 0 0 0 1\n"
                                        "l sphere lamp 0 0 4 2 2 3 .3\n"
                                        "w polygon floor 0 0 12 -5 -5 -1 5 -5 -1 5 5 -1 -5 5 -1\n",
                                        "tile.rad");
    RenderOptions ro;
    Renderer ren(scene, ro);
    View view;
    view.vp = {0, -6, 0};
    view.vdir = {0, 1, 0};
    view.vup = {0, 0, 1};
    REQUIRE(view.setup().empty());
    for (int ps : {1, 3, 4}) {
        FrameOptions fo;
        fo.xres = 70;
        fo.yres = 50;
        fo.ps = ps;
        fo.pt = 0.1;
        fo.threads = 2;
        std::vector<float> whole(3 * 70 * 50);
        FrameRenderer all(ren, view, fo);
        all.render(
            0, [&](int r, const float* rgb) { std::copy(rgb, rgb + 3 * 70, &whole[3 * 70 * r]); });
        for (const TileRect t : {TileRect{0, 0, 70, 50}, TileRect{13, 12, 45, 36},
                                 TileRect{32, 24, 70, 50}, TileRect{0, 0, 1, 1}}) {
            for (int threads : {1, 3}) {
                fo.region = t;
                fo.threads = threads;
                FrameRenderer part(ren, view, fo);
                int rows = 0;
                bool same = true;
                part.render(0, [&](int r, const float* rgb) {
                    same = same && r == t.y0 + rows;
                    for (int i = 0; i < 3 * t.width(); ++i)
                        same = same && rgb[i] == whole[3 * (70 * r + t.x0) + i];
                    ++rows;
                });
                INFO("ps " << ps << " tile " << t.x0 << " " << t.y0 << " " << t.x1 << " " << t.y1
                           << " threads " << threads);
                CHECK(rows == t.height());
                CHECK(same);
            }
        }
    }
}
