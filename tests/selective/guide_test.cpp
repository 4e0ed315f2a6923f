// guide_test.cpp: guides read in every format (Radiance, PNM natively, the rest through the
// OpenImageIO module), and plan pictures that never replace a file.
#include "rtrace_core/error.h"
#include "rtrace_core/picture.h"
#include "selective/guide.h"
#include "test_guides.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

using qsr_test::temp_path;
using rt::Guide;

TEST_CASE("guides in any format OIIO reads", "[guide]") {
    const int w = 8, h = 4;
    std::vector<float> ramp(static_cast<size_t>(w) * h);
    for (int i = 0; i < w * h; ++i) ramp[i] = static_cast<float>(i) / (w * h - 1);
    auto write = [&](const std::string& path, int nch, rt::PixelType type, float alpha) {
        std::vector<float> data(static_cast<size_t>(w) * h * nch);
        for (int i = 0; i < w * h; ++i)
            for (int c = 0; c < nch; ++c)
                data[static_cast<size_t>(i) * nch + c] =
                    (nch == 4 && c == 3) ? alpha : ramp[i] * ((nch == 1 || c == 1) ? 1.0f : 0.5f);
        rt::ImageWriteOptions wo;
        wo.type = type;
        wo.alpha = nch == 4 ? 3 : -1;
        rt::write_image_file(path, w, h, nch, data, "sampling_plan_test", wo);
    };
    struct Case {
        const char* name;
        int nch;
        rt::PixelType type;
        double tol;
    };
    // Written and read through OIIO (png, tif, exr, jpg-free) and here (pgm, ppm, pfm, hdr).
    for (const Case& c : {Case{"grey8.png", 1, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"rgba8.png", 4, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey16.tif", 1, rt::PixelType::UInt16, 0.5 / 65535},
                          Case{"rgb_half.exr", 3, rt::PixelType::Auto, 1e-3},
                          Case{"rgb_float.tif", 3, rt::PixelType::Float, 0.0},
                          Case{"grey.pgm", 1, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey16.pgm", 1, rt::PixelType::UInt16, 0.5 / 65535},
                          Case{"rgb.ppm", 3, rt::PixelType::UInt8, 0.5 / 255},
                          Case{"grey.pfm", 1, rt::PixelType::Float, 0.0},
                          Case{"rgb.pfm", 3, rt::PixelType::Float, 0.0},
                          Case{"rgb.hdr", 3, rt::PixelType::Auto, 0.01}}) {
        INFO(c.name);
        const std::string path = temp_path(c.name);
        write(path, c.nch, c.type, 1.0f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.width == w);
        REQUIRE(g.height == h);
        // The largest colour channel, alpha left out (green carries the ramp, red and blue half).
        for (int i = 0; i < w * h; ++i) REQUIRE(std::fabs(g.v[i] - ramp[i]) <= c.tol * std::max(1.0f, ramp[i]) + 1e-6);
    }
    // ASCII PGM with a comment, and a PFM written big-endian, bottom row first.
    {
        const std::string path = temp_path("ascii.pgm");
        FILE* f = std::fopen(path.c_str(), "w");
        std::fprintf(f, "P2\n# a comment\n3 2\n10\n0 5 10\n10 0 2\n");
        std::fclose(f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.v == std::vector<float>{0.0f, 0.5f, 1.0f, 1.0f, 0.0f, 0.2f});
    }
    {
        const std::string path = temp_path("big.pfm");
        FILE* f = std::fopen(path.c_str(), "wb");
        std::fprintf(f, "Pf\n2 2\n1.0\n");
        const unsigned char rows[16] = {0x3f, 0x80, 0, 0, 0x40, 0, 0, 0,   // bottom row: 1 2
                                        0x40, 0x40, 0, 0, 0x40, 0x80, 0, 0}; // top row: 3 4
        std::fwrite(rows, 1, 16, f);
        std::fclose(f);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.v == std::vector<float>{3.0f, 4.0f, 1.0f, 2.0f});
    }
    // A Radiance picture through our own reader, row 0 at the top.
    {
        rt::Picture p;
        p.width = w, p.height = h;
        p.rgb.assign(3 * w * h, 0.0f);
        p.px(3, 0)[1] = 1.0f;
        const std::string path = temp_path("guide.hdr");
        rt::write_picture_file(path, p);
        Guide g = rt::read_guide(path);
        std::remove(path.c_str());
        REQUIRE(g.at(3, 0) == Approx(1.0).epsilon(0.01));
        REQUIRE(g.at(3, 1) == 0.0f);
    }
    REQUIRE_THROWS_AS(rt::read_guide(temp_path("missing.png")), rt::Error);
}

TEST_CASE("plan pictures never replace a file", "[guide]") {
    const std::string path = temp_path("quadtree.png");
    std::vector<float> px(16, 1.0f);
    rt::write_image_file(path, 4, 4, 1, px, "test");
    Guide g = rt::read_guide(path);
    REQUIRE(g.v == px);
    REQUIRE_THROWS_AS(rt::write_image_file(path, 4, 4, 1, std::vector<float>(16, 0.0f), "test"), rt::Error);
    REQUIRE(rt::read_guide(path).v == px);
    std::remove(path.c_str());
    REQUIRE_THROWS_AS(rt::check_image_name(temp_path("plan.unknown_format")), rt::Error);
    REQUIRE_NOTHROW(rt::check_image_name(temp_path("plan.png")));
}
