// guide_rows_test.cpp: guides read a band of rows at a time (rt::ImageRows, rt::GuideRows): the
// values read_guide reads, pixel for pixel, in every format, whatever order the bands come in.
#include "rtrace_core/error.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/spill_file.h"
#include "selective/guide.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

using qsr_test::temp_path;

namespace {

constexpr int kW = 37, kH = 29;

// Values as floats, NaN compared equal to NaN (bit for bit).
bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Every row of the guide at `path` read through GuideRows in bands of `rows` rows that overlap
// by one (the adaptive plan's), then in a shuffled order, then top down again.
void check_bands(const std::string& path, const rt::Guide& whole) {
    rt::GuideRows g(path);
    REQUIRE(g.width() == whole.width);
    REQUIRE(g.height() == whole.height);
    auto check = [&](int r0, int r1) {
        INFO("rows " << r0 << ".." << r1);
        const rt::Guide b = g.band(r0, r1);
        REQUIRE(b.width == whole.width);
        REQUIRE(b.height == r1 - r0);
        const std::vector<float> want(whole.v.begin() + static_cast<std::ptrdiff_t>(r0) * whole.width,
                                      whole.v.begin() + static_cast<std::ptrdiff_t>(r1) * whole.width);
        REQUIRE(same_bits(b.v, want));
    };
    for (int r = 0; r < kH - 1; r += 4) check(r, std::min(kH, r + 5));
    REQUIRE(g.nonfinite() == whole.nonfinite); // every row read once
    std::mt19937 gen(3);
    for (int k = 0; k < 20; ++k) {
        const int r0 = std::uniform_int_distribution<int>(0, kH - 1)(gen);
        check(r0, std::uniform_int_distribution<int>(r0, kH)(gen));
    }
    for (int r = 0; r < kH; r += 8) check(r, std::min(kH, r + 8));
    REQUIRE(g.nonfinite() == whole.nonfinite); // each row counted once
}

} // namespace

TEST_CASE("guides read in bands: every format, any order of bands", "[guide]") {
    std::mt19937 gen(7);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<float> grey(static_cast<size_t>(kW) * kH), rgb(3 * grey.size());
    for (auto& v : grey) v = u(gen) < 0.8f ? 0.0f : u(gen);
    for (size_t i = 0; i < grey.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = grey[i] * (c == 1 ? 1.0f : u(gen));
    std::vector<float> odd = grey; // non-finite values, in a PFM
    odd[5] = NAN, odd[40] = INFINITY, odd[700] = -INFINITY;
    struct Case {
        const char* name;
        const std::vector<float>& data;
        int channels;
        rt::PixelType type;
        bool banded;
    };
    for (const Case& c : {Case{"grey.pgm", grey, 1, rt::PixelType::UInt8, true},
                          Case{"grey16.pgm", grey, 1, rt::PixelType::UInt16, true},
                          Case{"rgb.ppm", rgb, 3, rt::PixelType::UInt8, true},
                          Case{"grey.pfm", odd, 1, rt::PixelType::Float, true},
                          Case{"rgb.pfm", rgb, 3, rt::PixelType::Float, true},
                          Case{"rgb.hdr", rgb, 3, rt::PixelType::Auto, true},
                          Case{"grey.png", grey, 1, rt::PixelType::UInt8, true},
                          Case{"rgb16.png", rgb, 3, rt::PixelType::UInt16, true},
                          Case{"rgb.exr", rgb, 3, rt::PixelType::Float, true},
                          Case{"odd.tif", odd, 1, rt::PixelType::Float, true}}) {
        INFO(c.name);
        const std::string path = temp_path(c.name);
        std::remove(path.c_str());
        rt::ImageWriteOptions wo;
        wo.type = c.type;
        rt::write_image_file(path, kW, kH, c.channels, c.data, "guide_rows_test", wo);
        const rt::Guide whole = rt::read_guide(path);
        if (std::string(c.name) == "grey.pfm" || std::string(c.name) == "odd.tif") REQUIRE(whole.nonfinite == 3);
        REQUIRE(rt::ImageRows(path, "guide").banded() == c.banded);
        check_bands(path, whole);
        std::remove(path.c_str());
    }
    // ASCII PGM/PPM and Radiance pictures in every orientation: read once into a temporary file,
    // handed out in bands alike.
    for (int channels : {1, 3}) {
        const std::string path = temp_path("ascii.pnm");
        FILE* f = std::fopen(path.c_str(), "w");
        std::fprintf(f, "P%d\n# a comment\n%d %d\n1000\n", channels == 1 ? 2 : 3, kW, kH);
        for (size_t i = 0; i < grey.size(); ++i)
            for (int c = 0; c < channels; ++c)
                std::fprintf(f, "%d%c", static_cast<int>((channels == 1 ? grey[i] : rgb[3 * i + c]) * 1100), c + 1 == channels ? '\n' : ' ');
        std::fclose(f);
        REQUIRE(rt::ImageRows(path).banded());
        check_bands(path, rt::read_guide(path));
        std::remove(path.c_str());
    }
    const std::string usual = temp_path("usual.hdr");
    for (const char* res : {"-Y %d +X %d", "+Y %d +X %d", "-Y %d -X %d", "+Y %d -X %d", "+X %2$d -Y %1$d", "-X %2$d +Y %1$d",
                            "+X %2$d +Y %1$d", "-X %2$d -Y %1$d"}) {
        INFO(res);
        const std::string path = temp_path("turned.hdr"), r(res);
        FILE* f = std::fopen(path.c_str(), "wb");
        std::fprintf(f, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n");
        std::fprintf(f, (r + "\n").c_str(), kH, kW);
        const bool y_major = r[1] == 'Y', major_dec = r[0] == '-';
        const bool minor_dec = r[r.find(' ', 3) + 1] == '-';
        const int n = y_major ? kH : kW, len = y_major ? kW : kH;
        for (int sc = 0; sc < n; ++sc)
            for (int i = 0; i < len; ++i) {
                int x, row;
                if (y_major)
                    row = major_dec ? sc : kH - 1 - sc, x = minor_dec ? kW - 1 - i : i;
                else
                    x = major_dec ? kW - 1 - sc : sc, row = minor_dec ? i : kH - 1 - i;
                uint8_t e[4];
                const float px[3] = {grey[static_cast<size_t>(row) * kW + x], 0.5f * (x % 3), 0.0f};
                rt::rgb_to_rgbe(px, e);
                std::fwrite(e, 1, 4, f);
            }
        std::fclose(f);
        REQUIRE(rt::ImageRows(path).banded());
        const rt::Guide whole = rt::read_guide(path);
        if (r == "-Y %d +X %d") std::rename(path.c_str(), usual.c_str());
        REQUIRE(same_bits(whole.v, rt::read_guide(usual).v)); // one picture, however stored
        check_bands(r == "-Y %d +X %d" ? usual : path, whole);
        std::remove(path.c_str());
    }
    std::remove(usual.c_str());
}

TEST_CASE("guides read in bands: a damaged file is refused as read_guide refuses it", "[guide]") {
    auto message = [](const std::string& path, auto read) -> std::string {
        try {
            read(path);
        } catch (const rt::Error& e) {
            return e.what();
        }
        return "no error";
    };
    auto whole = [](const std::string& p) { rt::read_guide(p); };
    auto bands = [](const std::string& p) {
        rt::GuideRows g(p);
        g.scan();
    };
    // A binary PGM short of its last rows, a PFM with a bad scale, a truncated Radiance picture,
    // an ASCII PGM short of a value, a picture of columns short of its last, a PNG cut short.
    const std::string pgm = temp_path("short.pgm"), pfm = temp_path("scale.pfm"), hdr = temp_path("short.hdr"),
                      ascii = temp_path("short_ascii.pgm"), cols = temp_path("short_cols.hdr"),
                      png = temp_path("short.png");
    {
        FILE* f = std::fopen(pgm.c_str(), "wb");
        std::fprintf(f, "P5\n10 10\n255\n");
        for (int i = 0; i < 95; ++i) std::fputc(i, f);
        std::fclose(f);
        f = std::fopen(pfm.c_str(), "wb");
        std::fprintf(f, "Pf\n2 2\nnan\n");
        std::fclose(f);
        rt::Picture p;
        p.width = 40, p.height = 30;
        p.rgb.assign(3 * 40 * 30, 0.25f);
        std::remove(hdr.c_str());
        rt::write_picture_file(hdr, p);
        std::vector<char> bytes(200000);
        f = std::fopen(hdr.c_str(), "rb");
        const size_t n = std::fread(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
        f = std::fopen(hdr.c_str(), "wb");
        std::fwrite(bytes.data(), 1, n * 2 / 3, f);
        std::fclose(f);
        f = std::fopen(ascii.c_str(), "w");
        std::fprintf(f, "P2\n3 2\n255\n1 2 3\n4 5\n");
        std::fclose(f);
        f = std::fopen(cols.c_str(), "wb");
        std::fprintf(f, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+X 5 -Y 3\n");
        for (int i = 0; i < 3 * 4; ++i) std::fwrite("\x80\x80\x80\x81", 1, 4, f);
        std::fclose(f);
        std::remove(png.c_str());
        rt::write_image_file(png, 300, 200, 1, std::vector<float>(300 * 200, 0.5f), "guide_rows_test");
        f = std::fopen(png.c_str(), "rb");
        const size_t m = std::fread(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
        f = std::fopen(png.c_str(), "wb");
        std::fwrite(bytes.data(), 1, m / 2, f);
        std::fclose(f);
    }
    for (const std::string& path : {pgm, pfm, hdr, ascii, cols, png, temp_path("missing.pgm")}) {
        INFO(path);
        const std::string want = message(path, whole);
        REQUIRE(want != "no error");
        REQUIRE(message(path, bands) == want);
        std::remove(path.c_str());
    }
}

TEST_CASE("guides read in bands may be larger than memory", "[guide]") {
    // A PGM of 40000 x 30000 pixels (1.2 GB, a sparse file here): more than read_guide takes into
    // memory, read a band at a time all the same.
    const std::string path = temp_path("huge.pgm");
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fprintf(f, "P5\n40000 30000\n255\n");
    const long head = std::ftell(f);
    std::fclose(f);
    REQUIRE(::truncate(path.c_str(), head + 40000L * 30000L) == 0);
    f = std::fopen(path.c_str(), "r+b");
    std::fseek(f, head + 29999L * 40000L + 7, SEEK_SET); // the last row's pixel 7
    std::fputc(255, f);
    std::fclose(f);
    REQUIRE_THROWS_WITH(rt::read_guide(path), path + ": bad PNM file (size)");
    rt::GuideRows g(path);
    REQUIRE(g.width() == 40000);
    REQUIRE(g.height() == 30000);
    const rt::Guide last = g.band(29998, 30000);
    REQUIRE(last.v[40000 + 7] == 1.0f);
    REQUIRE(std::count(last.v.begin(), last.v.end(), 0.0f) == 2 * 40000 - 1);
    std::remove(path.c_str());
}

TEST_CASE("a plane in a temporary file reads in bands and writes as write_image_file writes it",
          "[guide]") {
    std::mt19937 gen(11);
    std::uniform_real_distribution<float> u(-0.2f, 1.3f);
    std::vector<float> v(static_cast<size_t>(kW) * 300);
    for (auto& x : v) x = u(gen);
    v[17] = NAN;
    auto spilled = [&] {
        auto f = std::make_unique<rt::SpillFile>("test plane");
        f->append(v.data(), v.size() * sizeof(float));
        return std::make_unique<rt::ImageRows>(std::move(f), kW, 300);
    };
    rt::GuideRows g(spilled());
    REQUIRE(g.height() == 300);
    const rt::Guide b = g.band(100, 164);
    REQUIRE(same_bits(b.v, std::vector<float>(v.begin() + 100 * kW, v.begin() + 164 * kW)));
    // (PNG, TIFF and EXR through OpenImageIO's scanline writes, a band at a time.)
    for (const char* name : {"w.hdr", "w.pgm", "w.ppm", "w.pfm", "w.png", "w.tif", "w.exr"}) {
        INFO(name);
        const std::string a = temp_path(std::string("a") + name), c = temp_path(std::string("c") + name);
        std::remove(a.c_str()), std::remove(c.c_str());
        rt::write_image_file(a, kW, 300, 1, v, "guide_rows_test");
        auto rows = spilled();
        rt::write_image_rows(c, *rows, "guide_rows_test");
        auto bytes = [](const std::string& p) {
            std::ifstream in(p, std::ios::binary);
            return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        };
        REQUIRE(bytes(a).size() > 1000);
        REQUIRE(qsr_test::without_dates(bytes(a)) == qsr_test::without_dates(bytes(c)));
        REQUIRE_THROWS_WITH(rt::write_image_rows(c, *rows, "x"), c + ": exists (never overwritten)");
        std::remove(a.c_str()), std::remove(c.c_str());
    }
}
