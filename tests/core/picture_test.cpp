// picture_test.cpp: Radiance RGBE reader/writer, resolution strings, RLE flavours, sparse pictures.
#include "rtrace_core/picture.h"

#include "rtrace_core/error.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <unistd.h>

using rt::Picture;

namespace {

std::string data_dir() {
    return QSR_TEST_DATA;
}

std::string to_bytes(const Picture& p) {
    std::ostringstream os;
    rt::write_picture(os, p);
    return os.str();
}

Picture from_bytes(const std::string& s, bool allow_truncated = false) {
    std::istringstream is(s);
    return rt::read_picture(is, "pic", allow_truncated);
}

Picture random_picture(int w, int h, unsigned seed) {
    Picture p;
    p.width = w;
    p.height = h;
    p.rgb.resize(3 * static_cast<size_t>(w) * h);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (size_t i = 0; i < p.rgb.size(); i += 3) {
        // Runs of equal pixels, as real pictures have, so every RLE packet kind appears.
        if (i > 0 && u(rng) < 0.4f) {
            for (int c = 0; c < 3; ++c)
                p.rgb[i + c] = p.rgb[i - 3 + c];
            continue;
        }
        float scale = std::pow(10.0f, 6.0f * u(rng) - 3.0f);
        for (int c = 0; c < 3; ++c)
            p.rgb[i + c] = scale * u(rng);
    }
    return p;
}

std::string error_of(const std::string& bytes, bool allow_truncated = false) {
    try {
        from_bytes(bytes, allow_truncated);
    } catch (const rt::Error& e) {
        CHECK(e.kind() == rt::ErrorKind::User);
        return e.what();
    }
    return "";
}

const char* kHead = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";

} // namespace

TEST_CASE("RGBE encoding matches setcolr byte for byte", "[picture]") {
    auto enc = [](float r, float g, float b) {
        float c[3] = {r, g, b};
        uint8_t o[4];
        rt::rgb_to_rgbe(c, o);
        return std::vector<int>{o[0], o[1], o[2], o[3]};
    };
    CHECK(enc(1, 1, 1) == std::vector<int>{128, 128, 128, 129});
    CHECK(enc(0.5f, 0.25f, 0.125f) == std::vector<int>{128, 64, 32, 128});
    CHECK(enc(3, 1, 0) == std::vector<int>{192, 64, 0, 130});
    // Truncation, not rounding: 0.999 * 128 = 127.87 -> 127; 0.001 * 128 = 0.128 -> 0.
    CHECK(enc(1, 0.999f, 0.001f) == std::vector<int>{128, 127, 0, 129});
    CHECK(enc(1000, 0, 0) == std::vector<int>{250, 0, 0, 138}); // 1000/1024*256 = 250
    CHECK(enc(0, 0, 0) == std::vector<int>{0, 0, 0, 0});
    CHECK(enc(1e-33f, 0, 0) == std::vector<int>{0, 0, 0, 0}); // at or below 1e-32: black
    // Negative and NaN channels are written as 0.
    CHECK(enc(-1, 1, std::nanf("")) == std::vector<int>{0, 128, 0, 129});
    CHECK(enc(std::nanf(""), std::nanf(""), std::nanf("")) == std::vector<int>{0, 0, 0, 0});
    CHECK(enc(-5, -5, -5) == std::vector<int>{0, 0, 0, 0});
    // Infinity saturates instead of overflowing the exponent byte.
    CHECK(enc(INFINITY, 0, 0)[3] == 255);
}

TEST_CASE("RGBE decoding matches colr_color", "[picture]") {
    auto dec = [](int r, int g, int b, int e) {
        uint8_t in[4] = {uint8_t(r), uint8_t(g), uint8_t(b), uint8_t(e)};
        float c[3];
        rt::rgbe_to_rgb(in, c);
        return std::vector<float>{c[0], c[1], c[2]};
    };
    CHECK(dec(128, 64, 32, 128) == std::vector<float>{128.5f / 256, 64.5f / 256, 32.5f / 256});
    CHECK(dec(128, 128, 128, 129) == std::vector<float>{128.5f / 128, 128.5f / 128, 128.5f / 128});
    CHECK(dec(0, 0, 0, 136) == std::vector<float>{0.5f, 0.5f, 0.5f});
    CHECK(dec(200, 100, 7, 0) == std::vector<float>{0, 0, 0}); // E = 0 is black
    // (0,0,0,1) is the sparse picture's black sample: 0.5 * 2^-135, a tiny positive value.
    std::vector<float> tiny = dec(0, 0, 0, 1);
    CHECK(tiny[0] == static_cast<float>(std::ldexp(0.5, -135)));
    CHECK(tiny[0] > 0.0f);
}

TEST_CASE("sample encoding keeps a black sample apart from no sample", "[picture]") {
    float black[3] = {0, 0, 0}, tiny[3] = {1e-35f, 0, 0}, one[3] = {1, 1, 1};
    uint8_t o[4];
    rt::rgb_to_rgbe_sample(black, o);
    CHECK((o[0] == 0 && o[1] == 0 && o[2] == 0 && o[3] == 1));
    rt::rgb_to_rgbe_sample(tiny, o);
    CHECK((o[0] == 0 && o[1] == 0 && o[2] == 0 && o[3] == 1));
    rt::rgb_to_rgbe_sample(one, o);
    CHECK((o[0] == 128 && o[1] == 128 && o[2] == 128 && o[3] == 129));
}

TEST_CASE("write then read gives back the encoded values, for flat and RLE widths", "[picture]") {
    for (int w : {1, 5, 16, 17, 100, 300, 40000}) {
        int h = w > 1000 ? 2 : 7;
        Picture p = random_picture(w, h, 17u + w);
        p.header.lines = {"rpict -x 100 scene.oct", "VIEW= -vtv -vp 1 2 3", "EXPOSURE= 2"};
        std::string bytes = to_bytes(p);
        Picture q = from_bytes(bytes);
        INFO("width " << w);
        REQUIRE(q.width == w);
        REQUIRE(q.height == h);
        CHECK(q.rows_read == h);
        CHECK(q.sampled.empty());
        CHECK(q.header.lines == p.header.lines);
        CHECK(q.header.format == "32-bit_rle_rgbe");
        size_t bad = 0;
        for (size_t i = 0; i < p.rgb.size(); i += 3) {
            uint8_t e[4];
            float expect[3];
            rt::rgb_to_rgbe(&p.rgb[i], e);
            rt::rgbe_to_rgb(e, expect);
            for (int c = 0; c < 3; ++c)
                bad += q.rgb[i + c] != expect[c];
        }
        CHECK(bad == 0);
        // Decoded values encode to the same bytes: a second round trip is exact.
        CHECK(to_bytes(q) == bytes);
        // The writer's resolution string and RLE choice.
        std::string res = "\n-Y " + std::to_string(h) + " +X " + std::to_string(w) + "\n";
        size_t at = bytes.find(res);
        REQUIRE(at != std::string::npos);
        const unsigned char* first =
            reinterpret_cast<const unsigned char*>(bytes.data()) + at + res.size();
        bool rle = w >= 17 && w <= 32767;
        CHECK((first[0] == 2 && first[1] == 2 && ((first[2] << 8) | first[3]) == w) == rle);
        if (!rle) CHECK(bytes.size() == at + res.size() + 4u * w * h);
    }
}

TEST_CASE("an RLE picture of constant rows is small", "[picture]") {
    Picture p;
    p.width = 1000;
    p.height = 3;
    p.rgb.assign(3 * 3000, 0.25f);
    std::string bytes = to_bytes(p);
    // Each plane of 1000 equal bytes is 8 run packets of 2 bytes: 4 + 4 * 16 per row.
    size_t at = bytes.find("+X 1000\n") + 8;
    CHECK(bytes.size() - at == 3u * (4 + 4 * 16));
    Picture q = from_bytes(bytes);
    CHECK(q.px(999, 2)[1] == 0.25f + 0.5f / 512);
}

TEST_CASE("header variables", "[picture]") {
    std::string s = "#?RADIANCE\r\noconv x.rad\r\nrpict -vf v.vf\nVIEW= -vtv -vp 0 0 0\n"
                    "EXPOSURE= 2\nVIEW= -vh 30\nEXPOSURE=0.5e1\nSOFTWARE= RADIANCE 6.1\n"
                    "FORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\x80\x80\x80\x81";
    Picture p = from_bytes(s);
    CHECK(p.header.lines.size() == 7);
    CHECK(p.header.lines[0] == "oconv x.rad");
    CHECK(p.header.format == "32-bit_rle_xyze");
    CHECK(p.header.exposure() == Approx(10.0));
    CHECK(p.header.view() == "-vtv -vp 0 0 0 -vh 30");
    CHECK(p.header.get("SOFTWARE").value() == "RADIANCE 6.1");
    CHECK_FALSE(p.header.get("GMT").has_value());
    CHECK_FALSE(p.header.is_sparse());
    CHECK(p.px(0, 0)[0] == 1.00390625f);
}

TEST_CASE("all eight orientations of the resolution string, any padding", "[picture]") {
    // A 3-wide, 2-high picture; pixel (x, row) has red = 10 * row + x + 1 (row 0 at the top).
    const int w = 3, h = 2;
    const char* orients[8][2] = {{"-Y", "+X"}, {"-Y", "-X"}, {"+Y", "+X"}, {"+Y", "-X"},
                                 {"+X", "+Y"}, {"+X", "-Y"}, {"-X", "+Y"}, {"-X", "-Y"}};
    for (auto& o : orients) {
        bool ymajor = o[0][1] == 'Y';
        int nmaj = ymajor ? h : w, nmin = ymajor ? w : h;
        std::string s = kHead;
        s += std::string("  ") + o[0] + "   " + std::to_string(nmaj) + "\t" + o[1] + "      " +
             std::to_string(nmin) + "  \n";
        for (int sidx = 0; sidx < nmaj; ++sidx)
            for (int i = 0; i < nmin; ++i) {
                // Radiance coordinates: x to the right, y up; '-' walks an axis downwards.
                int cmaj = o[0][0] == '-' ? nmaj - 1 - sidx : sidx;
                int cmin = o[1][0] == '-' ? nmin - 1 - i : i;
                int x = ymajor ? cmin : cmaj;
                int y = ymajor ? cmaj : cmin;
                int row = h - 1 - y;
                float v[3] = {float(10 * row + x + 1), 0, 0};
                uint8_t e[4];
                rt::rgb_to_rgbe(v, e);
                s.append(reinterpret_cast<char*>(e), 4);
            }
        INFO(o[0] << " " << o[1]);
        Picture p = from_bytes(s);
        REQUIRE(p.width == w);
        REQUIRE(p.height == h);
        for (int row = 0; row < h; ++row)
            for (int x = 0; x < w; ++x) {
                float v[3] = {float(10 * row + x + 1), 0, 0}, d[3];
                uint8_t e[4];
                rt::rgb_to_rgbe(v, e);
                rt::rgbe_to_rgb(e, d);
                CHECK(p.px(x, row)[0] == d[0]);
            }
    }
}

TEST_CASE("old-style run-length scanlines, with stacked repeat counts", "[picture]") {
    std::string s = std::string(kHead) + "-Y 2 +X 300\n";
    // Row 0: one pixel then a repeat of 43 + (1 << 8) = 299.
    s += std::string("\x0a\x14\x1e\x80", 4) + std::string("\x01\x01\x01\x2b", 4) +
         std::string("\x01\x01\x01\x01", 4);
    // Row 1: two pixels, a repeat of 3, then 295 flat pixels.
    s += std::string("\x80\x80\x80\x81", 4) + std::string("\x40\x40\x40\x81", 4) +
         std::string("\x01\x01\x01\x03", 4);
    for (int i = 0; i < 295; ++i)
        s += std::string("\x80\x00\x00\x82", 4);
    Picture p = from_bytes(s);
    CHECK(p.px(0, 0)[0] == 10.5f / 256);
    CHECK(p.px(299, 0)[2] == 30.5f / 256);
    CHECK(p.px(0, 1)[0] == 128.5f / 128);
    CHECK(p.px(4, 1)[0] == 64.5f / 128);
    CHECK(p.px(5, 1)[0] == 128.5f / 64);
    CHECK(p.px(299, 1)[1] == 0.5f / 64);
}

TEST_CASE("corrupt run-length data is an error, not an overrun", "[picture]") {
    std::string head = std::string(kHead) + "-Y 2 +X 20\n";
    // Embedded length 21 for a 20-pixel scanline.
    CHECK(error_of(head + std::string("\x02\x02\x00\x15", 4) + std::string(200, '\x01')) ==
          "pic: bad run-length data in scanline 0");
    // A run of 30 in a 20-pixel plane.
    CHECK(error_of(head + std::string("\x02\x02\x00\x14\x9e\x05", 6)) ==
          "pic: bad run-length data in scanline 0");
    // A literal of 25 bytes in a 20-pixel plane.
    CHECK(error_of(head + std::string("\x02\x02\x00\x14\x19", 5) + std::string(25, 'a')) ==
          "pic: bad run-length data in scanline 0");
    // An old-style repeat with nothing before it.
    CHECK(error_of(std::string(kHead) + "-Y 1 +X 4\n" + std::string("\x01\x01\x01\x04", 4)) ==
          "pic: bad run-length data in scanline 0");
}

TEST_CASE("a truncated picture is an error unless allowed", "[picture]") {
    Picture p = random_picture(128, 128, 5);
    std::ostringstream os;
    rt::PictureWriter w(os, p.header, 128, 128);
    std::vector<size_t> ends;
    for (int row = 0; row < 128; ++row) {
        w.write_row(p.px(0, row));
        ends.push_back(static_cast<size_t>(os.tellp()));
    }
    CHECK(w.rows_written() == 128);
    CHECK_THROWS_AS(w.write_row(p.px(0, 0)), rt::Error);
    std::string full = os.str();
    // Cut in the middle of scanline 17 (0-based): 17 complete scanlines.
    std::string cut = full.substr(0, ends[16] + 9);
    CHECK(error_of(cut) == "pic: truncated picture: 17 of 128 scanlines");
    Picture q = from_bytes(cut, true);
    CHECK(q.rows_read == 17);
    CHECK(q.width == 128);
    CHECK(q.height == 128);
    Picture whole = from_bytes(full);
    for (int x = 0; x < 128; ++x) {
        CHECK(q.px(x, 16)[0] == whole.px(x, 16)[0]);
        CHECK(q.px(x, 17)[0] == 0.0f);
    }
    // Cut right at a scanline boundary, and with no pixels at all.
    CHECK(error_of(full.substr(0, ends[99])) == "pic: truncated picture: 100 of 128 scanlines");
    size_t res_end = full.find("+X 128\n") + 7;
    CHECK(error_of(full.substr(0, res_end)) == "pic: truncated picture: 0 of 128 scanlines");
    CHECK(error_of(full.substr(0, 20)) == "pic: truncated header");
}

TEST_CASE("bad headers and resolution strings", "[picture]") {
    CHECK(error_of("") == "pic: not a Radiance picture");
    CHECK(error_of("\x89PNG\r\n\x1a\n") == "pic: not a Radiance picture");
    CHECK(error_of("P6\n3 2\n255\n") == "pic: not a Radiance picture");
    CHECK(error_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 10\n") ==
          "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\n\n-Y 10 +Y 10\n") == "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\n\n-Y 10 +X 0\n") == "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\n\n-Y 10 +X 1x0\n") == "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\n\n*Y 10 +X 10\n") == "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\n\n-Y 1 +X 1 -Z 3\n") == "pic: bad resolution string");
    CHECK(error_of("#?RADIANCE\nFORMAT=Radiance_spectra\n\n-Y 1 +X 1\n") ==
          "pic: unsupported picture format \"Radiance_spectra\"");
}

TEST_CASE("sparse pictures round trip, keeping black samples apart from no sample", "[picture]") {
    Picture p = random_picture(64, 9, 3);
    p.header.lines = {"qsrpict -vf v.vf scene.oct", "SAMPLED_PIXELS= 999"};
    p.sampled.assign(64 * 9, 0);
    std::mt19937 rng(11);
    for (auto& s : p.sampled)
        s = rng() % 3 == 0;
    // A sampled black pixel, a sampled negative one, a sampled one below RGBE's range,
    // and a bright unsampled one (its value must not be written).
    p.sampled[0] = 1;
    p.px(0, 0)[0] = p.px(0, 0)[1] = p.px(0, 0)[2] = 0.0f;
    p.sampled[1] = 1;
    p.px(1, 0)[0] = p.px(1, 0)[1] = p.px(1, 0)[2] = -3.0f;
    p.sampled[2] = 1;
    p.px(2, 0)[0] = 1e-36f;
    p.px(2, 0)[1] = p.px(2, 0)[2] = 0.0f;
    p.sampled[3] = 0;
    p.px(3, 0)[0] = 100.0f;
    size_t n = 0;
    for (auto s : p.sampled)
        n += s;
    std::string bytes = to_bytes(p);
    CHECK(bytes.find("SAMPLED_PIXELS= " + std::to_string(n) + "\n") != std::string::npos);
    CHECK(bytes.find("SAMPLED_PIXELS= 999") == std::string::npos);
    Picture q = from_bytes(bytes);
    REQUIRE(q.header.is_sparse());
    CHECK(q.header.get("SAMPLED_PIXELS").value() == std::to_string(n));
    REQUIRE(q.sampled.size() == p.sampled.size());
    CHECK(q.sampled == p.sampled);
    for (int i = 0; i < 3; ++i) {
        CHECK(q.px(i, 0)[0] >= 0.0f);
        CHECK(q.px(i, 0)[0] < 1e-38f);
    }
    CHECK(q.px(3, 0)[0] == 0.0f);
    for (size_t i = 0; i < p.sampled.size(); ++i) {
        if (!p.sampled[i] || i < 3) continue;
        uint8_t e[4];
        float expect[3];
        rt::rgb_to_rgbe_sample(&p.rgb[3 * i], e);
        rt::rgbe_to_rgb(e, expect);
        CHECK(q.rgb[3 * i] == expect[0]);
    }
    CHECK(to_bytes(q) == bytes);
    // Writing the same pixels as a full picture drops the SAMPLED_PIXELS line.
    Picture full = q;
    full.sampled.clear();
    Picture r = from_bytes(to_bytes(full));
    CHECK_FALSE(r.header.is_sparse());
    CHECK(r.sampled.empty());
}

TEST_CASE("write_picture_file goes through a temporary file", "[picture]") {
    char dirname[] = "/tmp/qsr_picture_testXXXXXX";
    REQUIRE(mkdtemp(dirname) != nullptr);
    std::string dir = dirname;
    std::string path = dir + "/out.hdr";
    Picture p = random_picture(20, 4, 9);
    rt::write_picture_file(path, p);
    rt::write_picture_file(path, p); // replacing an existing file is the caller's decision
    Picture q = rt::read_picture_file(path);
    CHECK(q.width == 20);
    int entries = 0;
    DIR* d = opendir(dir.c_str());
    while (dirent* e = readdir(d))
        if (e->d_name[0] != '.') ++entries;
    closedir(d);
    CHECK(entries == 1); // no temporary left behind
    std::remove(path.c_str());
    rmdir(dir.c_str());
    CHECK_THROWS_AS(rt::write_picture_file(dir + "/no/such/dir/x.hdr", p), rt::Error);
    try {
        rt::read_picture_file(dir + "/missing.hdr");
        FAIL("no error");
    } catch (const rt::Error& e) {
        CHECK(e.kind() == rt::ErrorKind::System);
    }
}

TEST_CASE("every stock rpict reference picture reads with the recorded means", "[picture]") {
    std::ifstream tsv(data_dir() + "/reference/stats.tsv");
    REQUIRE(tsv);
    std::string line;
    std::getline(tsv, line);
    std::vector<std::string> cols;
    {
        std::istringstream ss(line);
        std::string c;
        while (std::getline(ss, c, '\t'))
            cols.push_back(c);
    }
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < cols.size(); ++i)
        col[cols[i]] = i;
    REQUIRE(col.count("mean_r"));
    int checked = 0;
    while (std::getline(tsv, line)) {
        std::vector<std::string> f;
        std::istringstream ss(line);
        std::string c;
        while (std::getline(ss, c, '\t'))
            f.push_back(c);
        if (f.size() < cols.size()) continue;
        std::string path = data_dir() + "/reference/" + f[col["file"]];
        INFO(path);
        Picture p = rt::read_picture_file(path);
        REQUIRE(p.width == 128);
        REQUIRE(p.height == 128);
        CHECK(p.rows_read == 128);
        CHECK(p.header.view().find("-vtv") == 0);
        double sum[3] = {0, 0, 0};
        for (size_t i = 0; i < p.rgb.size(); i += 3)
            for (int k = 0; k < 3; ++k)
                sum[k] += p.rgb[i + k];
        const char* names[3] = {"mean_r", "mean_g", "mean_b"};
        for (int k = 0; k < 3; ++k) {
            double want = std::atof(f[col[names[k]]].c_str());
            double got = sum[k] / (128.0 * 128.0);
            if (want == 0.0)
                CHECK(got == 0.0);
            else
                CHECK(got == Approx(want).epsilon(0.005));
        }
        ++checked;
    }
    CHECK(checked == 18);
}

TEST_CASE("large pictures encode in bands with the same bytes as row by row", "[picture]") {
    Picture p = random_picture(1100, 1000, 21); // over 2^20 pixels: the banded, threaded path
    std::string whole = to_bytes(p);
    std::ostringstream os;
    rt::PictureWriter w(os, p.header, p.width, p.height);
    for (int row = 0; row < p.height; ++row)
        w.write_row(p.px(0, row));
    CHECK(whole == os.str());
}

TEST_CASE("PictureReader streams the rows read_picture reads, also of truncated and sparse files", "[picture]") {
    for (int w : {5, 64, 300, 40000}) { // flat, RLE, RLE with long literal runs, beyond one buffer
        Picture p = random_picture(w, 7, static_cast<unsigned>(w));
        p.header.lines = {"qsrpict -x 1", "VIEW= -vtv -vp 1 2 3"};
        if (w == 64) {
            p.header.lines.push_back("SAMPLED_PIXELS= 1");
            p.sampled.assign(static_cast<size_t>(w) * 7, 0);
            for (size_t i = 0; i < p.sampled.size(); i += 3)
                p.sampled[i] = 1;
        }
        const std::string bytes = to_bytes(p);
        const Picture whole = from_bytes(bytes);
        // Whole, and cut in the middle of the fifth row's data.
        for (size_t cut : {bytes.size(), bytes.size() - (bytes.size() - bytes.find("\n-Y")) / 4}) {
            std::istringstream is(bytes.substr(0, cut));
            rt::PictureReader r(is, "pic");
            CHECK(r.width() == w);
            CHECK(r.height() == 7);
            CHECK(r.header().view() == whole.header.view());
            std::vector<float> rgb(3 * static_cast<size_t>(w));
            std::vector<uint8_t> sampled(static_cast<size_t>(w));
            int row = 0;
            while (r.read_row(rgb.data(), sampled.data())) {
                for (int x = 0; x < w; ++x) {
                    REQUIRE(rgb[3 * x] == whole.px(x, row)[0]);
                    REQUIRE(rgb[3 * x + 2] == whole.px(x, row)[2]);
                    if (!whole.sampled.empty())
                        REQUIRE(sampled[x] == whole.sampled[static_cast<size_t>(row) * w + x]);
                }
                ++row;
            }
            CHECK(row == r.rows_read());
            CHECK(row == from_bytes(bytes.substr(0, cut), true).rows_read);
            if (cut == bytes.size()) CHECK(row == 7);
            else CHECK(row < 7);
        }
    }
    std::istringstream flipped(std::string(kHead) + "+Y 2 +X 2\n" + std::string(16, '\x10'));
    CHECK_THROWS_WITH(rt::PictureReader(flipped, "f.hdr"),
                      "f.hdr: scanlines not in the order qsrpict writes (-Y 2 +X 2)");
}

TEST_CASE("non-finite values are written as 0 and counted", "[picture]") {
    Picture p = random_picture(16, 2, 5);
    p.px(3, 0)[1] = std::nanf("");
    p.px(4, 1)[0] = INFINITY;
    p.px(4, 1)[2] = -INFINITY;
    std::ostringstream os;
    CHECK(rt::write_picture(os, p) == 2);
    Picture zeroed = p; // the same picture with those channels 0: the same bytes
    zeroed.px(3, 0)[1] = zeroed.px(4, 1)[0] = zeroed.px(4, 1)[2] = 0.0f;
    CHECK(os.str() == to_bytes(zeroed));
    std::ostringstream rows;
    rt::PictureWriter w(rows, {}, 16, 2);
    w.write_row(p.px(0, 0));
    w.write_row(p.px(0, 1));
    CHECK(w.nonfinite() == 2);
    CHECK(rt::nonfinite_warning(2) == "2 non-finite pixels (NaN or infinite values) written as 0");
}
