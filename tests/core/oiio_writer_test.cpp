// oiio_writer_test.cpp: rt::OiioWriter, a file written through OpenImageIO a band of rows at a
// time, is byte for byte what write_oiio_file writes from the whole image, in bands of any size;
// and a file it cannot make is refused with OpenImageIO's reason.
#include "rtrace_core/error.h"
#include "rtrace_core/image_oiio.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The bytes with every "YYYY:MM:DD hh:mm:ss" zeroed: TIFF and EXR record when they were written.
std::string without_dates(std::string s) {
    const std::string pat = "dddd:dd:dd dd:dd:dd";
    for (size_t i = 0; i + pat.size() <= s.size(); ++i) {
        size_t k = 0;
        while (k < pat.size() && (pat[k] == 'd' ? s[i + k] >= '0' && s[i + k] <= '9' : s[i + k] == pat[k])) ++k;
        if (k < pat.size()) continue;
        for (k = 0; k < pat.size(); ++k)
            if (pat[k] == 'd') s[i + k] = '0';
    }
    return s;
}

std::string temp(const std::string& name) { return "/tmp/qsr_oiio_writer_" + std::to_string(getpid()) + "_" + name; }

} // namespace

TEST_CASE("an image written through OpenImageIO band by band is the one written whole", "[oiio_writer]") {
    const int W = 53, H = 71;
    std::mt19937 gen(5);
    std::uniform_real_distribution<float> u(-0.1f, 1.2f);
    for (int channels : {1, 3})
        for (const char* ext : {".png", ".tif", ".exr"})
            for (int band : {1, 7, 64}) {
                INFO(channels << " channels, " << ext << ", bands of " << band);
                std::vector<float> v(static_cast<size_t>(W) * H * channels);
                for (float& x : v) x = u(gen);
                rt::ImageMeta meta;
                meta.attributes.push_back({"Software", "oiio_writer_test"});
                const std::string whole = temp(std::string("whole") + ext), rows = temp(std::string("rows") + ext);
                std::string why;
                REQUIRE(rt::write_oiio_file(whole, W, H, channels, v.data(), rt::PixelType::Auto, -1, meta, why));
                {
                    rt::OiioWriter out;
                    REQUIRE(out.open(rows, W, H, channels, rt::PixelType::Auto, -1, meta, why));
                    for (int y0 = 0; y0 < H; y0 += band) {
                        const int y1 = std::min(H, y0 + band);
                        REQUIRE(out.write(y0, y1, &v[static_cast<size_t>(y0) * W * channels], why));
                    }
                    REQUIRE(out.close(why));
                }
                const std::string a = bytes_of(whole), b = bytes_of(rows);
                REQUIRE(a.size() > 500);
                CHECK(without_dates(a) == without_dates(b));
                std::remove(whole.c_str()), std::remove(rows.c_str());
            }
}

TEST_CASE("OpenImageIO's writer: a file it cannot make, and one given up", "[oiio_writer]") {
    rt::ImageMeta meta;
    std::string why;
    {
        rt::OiioWriter out;
        REQUIRE_FALSE(out.open("/nonexistent-folder/x.png", 4, 4, 1, rt::PixelType::Auto, -1, meta, why));
        REQUIRE_FALSE(why.empty());
    }
    why.clear();
    {
        rt::OiioWriter out;
        REQUIRE_FALSE(out.open(temp("x.no-such-format"), 4, 4, 1, rt::PixelType::Auto, -1, meta, why));
        REQUIRE(why == "no image format for this file name");
    }
    const std::string path = temp("given_up.png");
    {
        rt::OiioWriter out; // two rows of four, then dropped: freed, the file left to its caller
        REQUIRE(out.open(path, 4, 4, 1, rt::PixelType::Auto, -1, meta, why));
        const std::vector<float> row(8, 0.5f);
        REQUIRE(out.write(0, 2, row.data(), why));
    }
    std::remove(path.c_str());
}
