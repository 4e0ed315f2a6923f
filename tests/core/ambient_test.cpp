// ambient_test.cpp: the irradiance cache: octree lookup against brute force, the -af record
// format, hemisphere layouts and gradients against analytic answers, and whole pictures against
// stock rpict's -ab 1 / -ab 2 references and its uncached (-aa 0) pictures.
#include "rtrace_core/ambient.h"
#include "rtrace_core/ambient_cache.h"
#include "rtrace_core/ambient_file.h"
#include "rtrace_core/ambient_hemi.h"
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/picture_stats.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <unistd.h>

using namespace rt;

namespace {

const std::string kRef = std::string(QSR_TEST_DATA) + "/reference/";

// A reference scene: the expanded copy (no !commands) where there is one, else the original.
Scene ref_scene(const std::string& name) {
    SceneReadOptions so;
    so.tools_dir = std::string(QSR_BUILD_DIR) + "/bin";
    std::string exp = kRef + "expanded/" + name + ".rad";
    return read_scene({std::ifstream(exp) ? exp : kRef + name + ".rad"}, so);
}

View ref_view(const std::string& name) {
    View v;
    read_view_file(v, kRef + name + ".vf");
    REQUIRE(v.setup().empty());
    return v;
}

View text_view(const std::string& opts) {
    View v;
    parse_view_string(v, opts, "test view");
    REQUIRE(v.setup().empty());
    return v;
}

// A closed furnace: a bubble of radius 1 and albedo 0.9 round a small lamp of radius 0.02 and
// radiance 1000 at its centre, and a view from inside it.
Scene furnace() {
    return read_scene_text(
        "void light lamp 0 0 3 1000 1000 1000\nlamp sphere bulb 0 0 4 0 0 0 0.02\n"
        "void plastic grey90 0 0 5 .9 .9 .9 0 0\ngrey90 bubble room 0 0 4 0 0 0 1\n",
        "furnace.rad");
}
View furnace_view() {
    return text_view("-vtv -vp 0 0.2 0 -vd 0 1 0.3 -vu 0 0 1 -vh 60 -vv 60");
}

struct Render {
    Picture pic;
    size_t records = 0;
    std::vector<AmbientRecord> recs;
    double minarad = 0;
};

// Renders like qsrpict -x res -y res -ps ps (jitter -pj, seed 0 = -u-).
Render render(const Scene& sc, const View& v, const RenderOptions& ro, int res, int threads,
              uint64_t seed = 0, double pj = 0.67, int ps = 1) {
    Renderer ren(sc, ro);
    FrameOptions fo;
    int x = res, y = res;
    double pa = 1;
    normaspect(v.aspect(), pa, x, y);
    fo.xres = x;
    fo.yres = y;
    fo.pj = pj;
    fo.ps = ps;
    fo.threads = threads;
    fo.seed = seed;
    FrameRenderer fr(ren, v, fo);
    Render out;
    out.pic.width = x;
    out.pic.height = y;
    out.pic.rgb.resize(static_cast<size_t>(3) * x * y);
    out.pic.rows_read = y;
    fr.render(0,
              [&](int row, const float* rgb) { std::copy(rgb, rgb + 3 * x, out.pic.px(0, row)); });
    ren.ambient().finish();
    out.records = ren.ambient().records();
    if (auto* ic = dynamic_cast<IrradianceCache*>(&ren.ambient())) {
        out.minarad = ic->min_radius();
        if (ic->cache())
            ic->cache()->for_each([&](const AmbientRecord& r) { out.recs.push_back(r); });
    }
    return out;
}

double mean3(const Picture& p) {
    auto m = picture_mean(p);
    return (m[0] + m[1] + m[2]) / 3;
}

bool sane(const Picture& p) {
    for (float f : p.rgb)
        if (!(f >= 0) || !std::isfinite(f)) return false;
    return true;
}

// The reference table: file name -> recorded command.
std::vector<std::pair<std::string, std::string>> ref_table() {
    std::ifstream f(kRef + "stats.tsv");
    std::vector<std::pair<std::string, std::string>> t;
    std::string line;
    std::getline(f, line);
    while (std::getline(f, line)) {
        auto tab = line.find('\t');
        auto tab2 = line.find('\t', tab + 1);
        t.push_back({line.substr(0, tab), line.substr(tab + 1, tab2 - tab - 1)});
    }
    return t;
}

// The value after an option in a recorded command ("-ab 2" -> "2"), or "".
std::string arg_of(const std::string& cmd, const std::string& opt) {
    std::istringstream in(cmd);
    for (std::string w; in >> w;)
        if (w == opt && in >> w) return w;
    return "";
}

// A hit on the floor of `ren`'s scene at (x, y, 0), seen from above, with its own random stream.
Ray floor_ray(const Renderer& ren, double x, double y, Rng* rng) {
    Ray r = ren.primary(Vec3(x, y, 0.5), Vec3(0, 0, -1), 0, rng);
    Hit h;
    REQUIRE(ren.bvh().intersect(r.org, r.dir, 0, -1, h));
    r.t = h.t;
    r.hit = h;
    return r;
}

} // namespace

TEST_CASE("ambient: octree visits every record that can reach a point", "[ambient]") {
    const double aa = 0.2;
    // With room to spare, and with so little that the node limit (half the records) is reached.
    for (size_t capacity : {size_t(100000), size_t(3000)}) {
        AmbientCache cache(Vec3(-1, -2, -3), 10.0, aa, capacity);
        Rng rng(7);
        std::vector<const AmbientRecord*> all;
        for (int i = 0; i < 3000; ++i) {
            AmbientRecord r;
            // Some land outside the cube: they must still be found.
            const double lo[3] = {-1, -2, -3};
            for (int k = 0; k < 3; ++k)
                r.pos[k] = static_cast<float>(lo[k] - 0.5 + 11 * rng.next());
            r.radius = static_cast<float>(std::exp(std::log(0.01) + rng.next() * std::log(400.0)));
            const AmbientRecord* p = cache.insert(r);
            REQUIRE(p != nullptr);
            all.push_back(p);
        }
        REQUIRE(cache.size() == 3000);
        if (capacity == 3000)
            CHECK(cache.bytes() <= 3000 * sizeof(AmbientRecord) + 1500 * 8 * 3 * 8 + 4096);
        for (int q = 0; q < 2000; ++q) {
            Vec3 p(-1 + 10 * rng.next(), -2 + 10 * rng.next(), -3 + 10 * rng.next());
            std::set<const AmbientRecord*> seen;
            cache.visit(p, 0, [&](const AmbientRecord& r) { seen.insert(&r); });
            for (const AmbientRecord* r : all)
                if (length(p - r->p()) < r->radius * aa) REQUIRE(seen.count(r) == 1);
        }
    }
}

TEST_CASE("ambient: the cache refuses records beyond its limit", "[ambient]") {
    AmbientCache cache(Vec3(0, 0, 0), 1.0, 0.2, 10);
    AmbientRecord r;
    r.radius = 0.1f;
    for (int i = 0; i < 10; ++i)
        REQUIRE(cache.insert(r) != nullptr);
    REQUIRE(cache.insert(r) == nullptr);
    REQUIRE(cache.size() == 10);
}

TEST_CASE("ambient: -af records survive the round trip through their file encoding", "[ambient]") {
    AmbientRecord r;
    const float v[17] = {0.5f, 1.25f, -2,   3e-3f, 0,     0.6f,  0.8f, 0.125f, 1e-4f,
                         -7,   0,     2.5f, 0,     -0.5f, 0.25f, 1.5f, 1e3f};
    r.weight = v[0];
    for (int k = 0; k < 3; ++k) {
        r.pos[k] = v[1 + k];
        r.normal[k] = v[4 + k];
        r.gpos[k] = v[8 + k];
        r.gdir[k] = v[11 + k];
        r.value[k] = v[14 + k];
    }
    r.radius = v[7];
    r.radius1 = 0.375f;
    r.udir[0] = 0.8f;
    r.udir[2] = -0.6f;
    r.level = 3;
    unsigned char buf[AmbientFile::kRecordSize];
    AmbientFile::encode(r, buf);
    AmbientRecord back;
    REQUIRE(AmbientFile::decode(buf, back));
    CHECK(back.level == 3);
    CHECK(back.weight == r.weight);
    CHECK(back.radius == r.radius);
    CHECK(back.radius1 == r.radius1);
    for (int k = 0; k < 3; ++k) {
        CHECK(back.udir[k] == r.udir[k]);
        CHECK(back.pos[k] == r.pos[k]);
        CHECK(back.normal[k] == r.normal[k]);
        CHECK(back.gpos[k] == r.gpos[k]);
        CHECK(back.gdir[k] == r.gdir[k]);
        CHECK(back.value[k] == r.value[k]);
    }
    // Big-endian: the weight 0.5 is 3f 00 00 00 after the level byte.
    CHECK(buf[1] == 0x3f);
    CHECK(buf[2] == 0x00);
    // A record with a NaN, a negative value or a zero radius is refused.
    for (size_t k = AmbientFile::kRecordSize - 4; k < AmbientFile::kRecordSize; ++k)
        buf[k] = 0xff;
    CHECK_FALSE(AmbientFile::decode(buf, back));
    r.radius = 0;
    AmbientFile::encode(r, buf);
    CHECK_FALSE(AmbientFile::decode(buf, back));
    r.radius = 0.5f; // a second radius needs a unit axis
    r.udir[0] = 0.5f;
    AmbientFile::encode(r, buf);
    CHECK_FALSE(AmbientFile::decode(buf, back));
}

TEST_CASE(
    "ambient: -af files: create and append and share and refuse other options and other programs",
    "[ambient]") {
    char tmpl[] = "/tmp/qsr_amb_XXXXXX";
    REQUIRE(mkdtemp(tmpl));
    const std::string dir = tmpl, path = dir + "/a.amb";
    const std::string opts = "-ab 1 -aa 0.2 -ad 512", cube = "0 0 0 6";
    auto rec = [](float x) {
        AmbientRecord r;
        r.pos[0] = x;
        r.radius = 0.5f;
        r.value[1] = x;
        return r;
    };
    {
        AmbientFile a(path, "qsrpict " + opts, opts, cube);
        CHECK(a.take_loaded().empty());
        // A second writer on the same file (fcntl locks are per process, so the order is by hand).
        AmbientFile b(path, "qsrpict " + opts, opts, cube);
        CHECK(a.sync({rec(1), rec(2)}).empty());
        auto got = b.sync({rec(3)});
        REQUIRE(got.size() == 2);
        CHECK(got[0].pos[0] == 1);
        CHECK(got[1].pos[0] == 2);
        got = a.sync({});
        REQUIRE(got.size() == 1);
        CHECK(got[0].pos[0] == 3);
    }
    {
        AmbientFile c(path, "qsrpict " + opts, opts, cube);
        auto all = c.take_loaded();
        REQUIRE(all.size() == 3);
        CHECK(all[2].value[1] == 3);
        CHECK(c.bad_records() == 0);
    }
    // Other options: refused, naming what differs.
    try {
        AmbientFile d(path, "qsrpict", "-ab 2 -aa 0.2 -ad 1024", cube);
        FAIL("a file with other options was accepted");
    } catch (const Error& e) {
        CHECK(e.exit_code() == 1);
        CHECK(std::string(e.what()) ==
              "ambient file \"" + path +
                  "\" was written with other ambient options: this run has -ab 2 (file: "
                  "-ab 1), -ad 1024 (file: -ad 512); give the same options or another file");
    }
    // A switch that differs (-aH, the Hessian radii) is named as a switch.
    {
        const std::string p2 = dir + "/h.amb";
        { AmbientFile h(p2, "qsrpict", "-ab 1 -bv+ -aH+", cube); }
        CHECK_THROWS_WITH(AmbientFile(p2, "qsrpict", "-ab 1 -bv+ -aH-", cube),
                          Catch::Contains("this run has -aH- (file: -aH+); give the same"));
        // A file of the earlier 69-byte records (magic "QSA" 69) is refused by name.
        std::fstream f(p2, std::ios::in | std::ios::out | std::ios::binary);
        std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        const size_t m = all.find(std::string("\n\nQSA") + char(AmbientFile::kRecordSize));
        REQUIRE(m != std::string::npos);
        f.seekp(static_cast<std::streamoff>(m + 5));
        f.put(char(69));
        f.close();
        CHECK_THROWS_WITH(AmbientFile(p2, "qsrpict", "-ab 1 -bv+ -aH+", cube),
                          Catch::Contains("holds 69-byte records of another qsrpict version (this "
                                          "one writes 85); give another file"));
        std::remove(p2.c_str());
    }
    CHECK_THROWS_WITH(
        AmbientFile(path, "qsrpict", opts, "0 0 0 7"),
        Catch::Contains("was written for another scene (scene cube 0 0 0 6; this scene 0 0 0 7)"));
    // A record cut off by a writer that died mid-write is dropped, the rest kept.
    {
        std::ofstream f(path, std::ios::app | std::ios::binary);
        f << "partial";
    }
    {
        AmbientFile e(path, "qsrpict " + opts, opts, cube);
        CHECK(e.take_loaded().size() == 3);
        CHECK(e.bad_records() == 1);
    }
    {
        AmbientFile e(path, "qsrpict " + opts, opts, cube);
        CHECK(e.take_loaded().size() == 3);
        CHECK(e.bad_records() == 0); // the tail was cut
    }
    // Stock Radiance's file (magic 561 after the header) and a picture are refused.
    const std::string stock = dir + "/stock.amb";
    {
        std::ofstream f(stock, std::ios::binary);
        f << "#?RADIANCE\nrtrace -av 0 0 0 -aw 0 -ab 1 -aa 0.2 -ad 512 -as 128 -ar 64 x.oct\n"
             "SOFTWARE= RADIANCE 6.1\nFORMAT=Radiance_ambval\n\n"
          << '\x02' << '\x31';
    }
    CHECK_THROWS_WITH(AmbientFile(stock, "qsrpict", opts, cube),
                      Catch::Contains("was written by another program (rtrace -av 0 0 0") &&
                          Catch::Contains("qsrpict reads only the ambient files qsrpict writes"));
    CHECK_THROWS_WITH(AmbientFile(kRef + "indirect_ab1.hdr", "qsrpict", opts, cube),
                      Catch::Contains("is not a Radiance ambient file (FORMAT=32-bit_rle_rgbe)"));
    std::remove(path.c_str());
    std::remove(stock.c_str());
    ::rmdir(tmpl);
}

TEST_CASE("ambient: hemisphere layouts: cells and neighbours and Ward-Heckbert boundary weights",
          "[ambient]") {
    for (auto kind : {HemiLayout::Square, HemiLayout::Polar}) {
        const int n1 = kind == HemiLayout::Square ? 9 : 5, n2 = kind == HemiLayout::Square ? 9 : 16;
        HemiLayout h = HemiLayout::build(kind, n1, n2);
        // Uniform points in a cell land in the disk and are unit directions on the upper side.
        Rng rng(3);
        for (int i = 0; i < h.cells(); ++i)
            for (int k = 0; k < 20; ++k) {
                Vec3 d = h.direction(i, rng.next(), rng.next());
                CHECK(length(d) == Approx(1).epsilon(1e-9));
                CHECK(d.z >= 0);
            }
        // Divergence theorem: a cell's boundary weights, taken outward, add up to the integral
        // of -div(t - (t.w) w) = -3 (t.w) over it, i.e. to -3 times the cell's moment of w (the
        // horizon adds nothing: there the flow runs along it).
        std::vector<double> gx(h.cells(), 0), gy(h.cells(), 0);
        for (const auto& e : h.edges) {
            gx[e.a] += e.gx;
            gy[e.a] += e.gy;
            gx[e.b] -= e.gx;
            gy[e.b] -= e.gy;
        }
        const int m = 40;
        for (int i = 0; i < h.cells(); ++i) {
            double mx = 0, my = 0; // the moment, from a fine grid of points (the map keeps area)
            for (int u = 0; u < m; ++u)
                for (int w = 0; w < m; ++w) {
                    Vec3 d = h.direction(i, (u + 0.5) / m, (w + 0.5) / m);
                    mx += d.x;
                    my += d.y;
                }
            const double area = kPi / h.cells();
            mx *= area / (m * m);
            my *= area / (m * m);
            CHECK(gx[i] == Approx(-3 * mx).margin(5e-3 * area));
            CHECK(gy[i] == Approx(-3 * my).margin(5e-3 * area));
        }
        for (int i = 0; i < h.cells(); ++i) {
            const int nn = h.nbr_first[i + 1] - h.nbr_first[i];
            CHECK(nn >= 3);
            CHECK(nn <= 8);
        }
    }
    // Polar cells: the theta boundary between rows j-1 and j in column k carries Ward & Heckbert's
    // weight sin(t) cos^2(t) 2 pi / N toward the column's azimuth (sin^2 t = j / M).
    const int M = 6, N = 20;
    HemiLayout p = HemiLayout::build(HemiLayout::Polar, M, N);
    int found = 0;
    for (const auto& e : p.edges)
        if (e.b == e.a + N) {
            const int j = e.b / N, k = e.b % N;
            const double s = std::sqrt(double(j) / M), c2 = 1 - double(j) / M;
            const double phi = 2 * kPi * (k + 0.5) / N, w = s * c2 * 2 * std::sin(kPi / N);
            CHECK(e.gx == Approx(w * std::cos(phi)).margin(5e-3 * w));
            CHECK(e.gy == Approx(w * std::sin(phi)).margin(5e-3 * w));
            ++found;
        }
    CHECK(found == (M - 1) * N);
}

TEST_CASE("ambient: gradients agree with finite differences of the irradiance", "[ambient]") {
    // A floor (only there to be hit) and a glowing wall panel at x = 1 that only ambient rays
    // see: irradiance on the floor grows toward the panel and when the normal tilts toward it.
    const std::string text = "void plastic black 0 0 5 0 0 0 0 0\n"
                             "black polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n"
                             "void glow panel 0 0 4 1 1 1 0\n"
                             "panel polygon wall 0 0 12 1 -1 0 1 -1 1 1 1 1 1 1 0\n";
    Scene sc = read_scene_text(text, "panel.rad");
    RenderOptions ro;
    ro.ab = 1;
    ro.ad = 4096;
    ro.as = 0;
    ro.ar = 0;     // no radius limits
    ro.ah = false; // the cells' gradients (-aH+ takes the triangles' positional one, capped)
    Renderer ren(sc, ro);
    auto& ic = dynamic_cast<IrradianceCache&>(ren.ambient());
    auto irradiance = [&](double x, const Vec3& n, int seeds, Vec3* gpos, Vec3* gdir) {
        double e = 0;
        Vec3 gp, gd;
        for (int s = 0; s < seeds; ++s) {
            Rng rng(100 + s);
            Ray r = floor_ray(ren, x, 0, &rng);
            HemisphereResult h = ic.sample_hemisphere(r, n, Color(1, 1, 1), 1.0, true);
            REQUIRE(h.complete);
            e += bright(h.value);
            gp += h.gpos;
            gd += h.gdir;
        }
        if (gpos) *gpos = gp * (1.0 / seeds);
        if (gdir) *gdir = gd * (1.0 / seeds);
        return e / seeds;
    };
    const Vec3 up(0, 0, 1);
    Vec3 gp, gd;
    const double e0 = irradiance(0, up, 8, &gp, &gd);
    const double d = 0.05;
    const double fd =
        (irradiance(d, up, 8, nullptr, nullptr) - irradiance(-d, up, 8, nullptr, nullptr)) /
        (2 * d) / e0;
    INFO("translational: finite difference " << fd << ", gradient " << gp.x);
    CHECK(fd > 0.5);
    CHECK(gp.x == Approx(fd).epsilon(0.1));
    CHECK(std::fabs(gp.y) < 0.05 * fd);
    CHECK(std::fabs(gp.z) < 1e-9); // in the tangent plane
    // Tilting the normal toward the panel by a: E changes by gdir . (n x n') = gdir.y * sin(a).
    const double a = 0.05;
    const double tilt = (irradiance(0, Vec3(std::sin(a), 0, std::cos(a)), 8, nullptr, nullptr) -
                         irradiance(0, Vec3(-std::sin(a), 0, std::cos(a)), 8, nullptr, nullptr)) /
                        (2 * std::sin(a)) / e0;
    INFO("rotational: finite difference " << tilt << ", gradient " << gd.y);
    CHECK(tilt > 0.5);
    CHECK(gd.y == Approx(tilt).epsilon(0.1));
}

TEST_CASE("ambient: -aa 0 divisions follow the ray weight", "[ambient]") {
    Scene sc = read_scene_text("void plastic g 0 0 5 .5 .5 .5 0 0\n"
                               "g polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
                               "floor.rad");
    RenderOptions ro;
    ro.ab = 1;
    ro.aa = 0;
    Renderer ren(sc, ro);
    auto& ic = dynamic_cast<IrradianceCache&>(ren.ambient());
    Rng rng(1);
    Ray r = floor_ray(ren, 0, 0, &rng);
    const Vec3 up(0, 0, 1);
    CHECK(ic.sample_hemisphere(r, up, Color(0.5), 1.0, false).cells == 23 * 23); // sqrt(512) = 22.6
    CHECK(ic.sample_hemisphere(r, up, Color(0.5), 0.25, false).cells ==
          11 * 11); // sqrt(128) = 11.3
    CHECK(ic.sample_hemisphere(r, up, Color(0.5), 1e-3, false).cells == 1);
    // Cached values take at least 7 x 7 cells, whatever the weight.
    CHECK(ic.sample_hemisphere(r, up, Color(1), 1e-3, true).cells == 49);
    // An open sky gives nothing, and no distances: the radius is the largest allowed.
    HemisphereResult h = ic.sample_hemisphere(r, up, Color(1), 1.0, true);
    CHECK(h.value.is_black());
    CHECK(h.radius == Approx(ic.max_radius()));
}

TEST_CASE(
    "ambient: every -ab 1 and -ab 2 stock picture: mean within 3% and clamped rRMS4 within 8%",
    "[ambient][reference]") {
    int n = 0;
    for (auto& [file, cmd] : ref_table()) {
        if ((file.find("_ab1") == std::string::npos && file.find("_ab2") == std::string::npos) ||
            file.find("nocache") != std::string::npos)
            continue;
        const std::string name = file.substr(0, file.find("_ab"));
        RenderOptions ro;
        ro.ab = std::stoi(arg_of(cmd, "-ab"));
        Render out = render(ref_scene(name), ref_view(name), ro, 128, 2);
        Picture ref = read_picture_file(kRef + file);
        RefComparison c = compare_to_reference(ref, out.pic);
        INFO(file << ": mean " << c.mean_rel_diff[0] << " " << c.mean_rel_diff[1] << " "
                  << c.mean_rel_diff[2] << ", rrms4_clamped " << c.rrms4_clamped << ", "
                  << out.records << " records");
        CHECK_FALSE(c.has_nan);
        for (int k = 0; k < 3; ++k)
            CHECK(std::fabs(c.mean_rel_diff[k]) <= 0.03);
        CHECK(c.rrms4_clamped <= 0.08);
        ++n;
    }
    CHECK(n == 4);
}

TEST_CASE("ambient: -aa 0 against the uncached stock pictures: mean within 2%",
          "[ambient][reference]") {
    int n = 0;
    for (auto& [file, cmd] : ref_table()) {
        if (file.find("_nocache") == std::string::npos) continue;
        const std::string name = file.substr(0, file.find("_ab"));
        RenderOptions ro;
        ro.ab = std::stoi(arg_of(cmd, "-ab"));
        ro.aa = std::stod(arg_of(cmd, "-aa"));
        REQUIRE(ro.aa == 0);
        ro.ad = 512; // the recorded -ad 2048 takes 4x as long; the mean converges either way
        Render out = render(ref_scene(name), ref_view(name), ro, 128, 2);
        RefComparison c = compare_to_reference(read_picture_file(kRef + file), out.pic);
        INFO(file << ": mean " << c.mean_rel_diff[0] << " " << c.mean_rel_diff[1] << " "
                  << c.mean_rel_diff[2]);
        CHECK_FALSE(c.has_nan);
        CHECK(out.records == 0);
        for (int k = 0; k < 3; ++k)
            CHECK(std::fabs(c.mean_rel_diff[k]) <= 0.02);
        ++n;
    }
    CHECK(n == 2);
}

TEST_CASE("ambient: the error figures hold for 1 and 3 threads", "[ambient][reference]") {
    Scene sc = ref_scene("indirect");
    View v = ref_view("indirect");
    RenderOptions ro;
    ro.ab = 1;
    Picture ref = read_picture_file(kRef + "indirect_ab1.hdr");
    for (int threads : {1, 3, -1}) { // -1: -aH- (split-sphere radii) on 2 threads
        ro.ah = threads > 0;
        RefComparison c =
            compare_to_reference(ref, render(sc, v, ro, 128, threads < 0 ? 2 : threads).pic);
        INFO(threads << " threads: mean " << c.mean_rel_diff[1] << ", rrms4_clamped "
                     << c.rrms4_clamped);
        for (int k = 0; k < 3; ++k)
            CHECK(std::fabs(c.mean_rel_diff[k]) <= 0.03);
        CHECK(c.rrms4_clamped <= 0.08);
    }
}

TEST_CASE("ambient: with the cache, 1, 2 and 3 threads give the same picture, and so does every "
          "run (-ab 1 and 2, -ps 1 and 4, -aw, -aH-)",
          "[ambient]") {
    // 136 pixels across: three chunks a band (64, 64, 8), so chunks share the cache sideways.
    Scene sc = ref_scene("indirect");
    View v = ref_view("indirect");
    struct Case {
        const char* what;
        int ab, ps, aw;
        bool ah;
    };
    for (const Case& c :
         {Case{"-ab 1 -ps 1", 1, 1, 0, true}, Case{"-ab 1 -ps 4", 1, 4, 0, true},
          Case{"-ab 2 -ps 1", 2, 1, 0, true}, Case{"-ab 2 -ps 4", 2, 4, 0, true},
          Case{"-ab 1 -ps 1 -aw 10", 1, 1, 10, true}, Case{"-ab 1 -ps 1 -aH-", 1, 1, 0, false},
          Case{"-ab 2 -ps 4 -aH-", 2, 4, 0, false}}) {
        RenderOptions ro;
        ro.ab = c.ab;
        ro.aw = c.aw;
        ro.ah = c.ah;
        ro.ad = 128; // fewer rays: the same cache, sooner
        ro.as = 32;
        INFO(c.what);
        const Render one = render(sc, v, ro, 136, 1, 0, 0.67, c.ps);
        REQUIRE(one.pic.width == 136);
        REQUIRE(one.records > 100);
        REQUIRE(sane(one.pic));
        for (int threads : {2, 3, 2}) {
            const Render more = render(sc, v, ro, 136, threads, 0, 0.67, c.ps);
            INFO(threads << " threads: " << more.records << " records against " << one.records);
            CHECK(more.records == one.records);
            CHECK(more.pic.rgb == one.pic.rgb);
        }
    }
}

TEST_CASE("ambient: a closed furnace of albedo 0.9 gives the geometric series of bounces",
          "[ambient]") {
    // Inside a sphere, light reflected anywhere spreads evenly over the whole sphere, so the
    // indirect radiance is uniform: rho L (a/R)^2 (rho + rho^2 + ... + rho^N) at -ab N for a
    // source of radius a and radiance L at the centre.
    const double rho = 0.9, L = 1000, a = 0.02;
    Scene sc = furnace();
    View v = furnace_view();
    RenderOptions ro;
    ro.lr = 20; // -ab 8 needs reflection depth beyond rpict's default 7
    const double direct = mean3(render(sc, v, ro, 32, 2).pic);
    double last = 0;
    for (int ab : {1, 2, 4, 8}) {
        ro.ab = ab;
        Picture p = render(sc, v, ro, 32, 2).pic;
        REQUIRE(sane(p));
        double series = 0;
        for (int k = 1; k <= ab; ++k)
            series += std::pow(rho, k);
        const double expect = rho * L * a * a * series, got = mean3(p) - direct;
        INFO("-ab " << ab << ": indirect " << got << ", geometric series " << expect << ", limit "
                    << rho * L * a * a * rho / (1 - rho));
        CHECK(got == Approx(expect).epsilon(0.02));
        CHECK(got > last);
        last = got;
    }
}

TEST_CASE(
    "ambient: -ab 8 and -ar 0 and -ar 4096 and -aa 0.01 and -ad 1 and -as 0 give sane pictures",
    "[ambient]") {
    Scene sc = ref_scene("box_plastic");
    View v = ref_view("box_plastic");
    RenderOptions ro;
    ro.ab = 1;
    const double base = mean3(render(sc, v, ro, 48, 2).pic);
    struct Case {
        const char* what;
        RenderOptions o;
    };
    std::vector<Case> cases;
    auto with = [&](const char* what, auto f) {
        RenderOptions o = ro;
        f(o);
        cases.push_back({what, o});
    };
    with("-ar 0", [](RenderOptions& o) { o.ar = 0; });
    with("-ar 4096", [](RenderOptions& o) { o.ar = 4096; });
    with("-aa 0.01", [](RenderOptions& o) { o.aa = 0.01; });
    with("-ad 1", [](RenderOptions& o) { o.ad = 1; });
    with("-as 0", [](RenderOptions& o) { o.as = 0; });
    for (auto& c : cases) {
        Render out = render(sc, v, c.o, 48, 2);
        INFO(c.what << ": mean " << mean3(out.pic) << " against " << base << ", " << out.records
                    << " records");
        CHECK(sane(out.pic));
        CHECK(mean3(out.pic) == Approx(base).epsilon(0.05));
    }
    // More bounces: no blow-up, each adds less than the one before (the series converges).
    double m[9] = {0};
    for (int ab : {2, 4, 8}) {
        RenderOptions o = ro;
        o.ab = ab;
        Picture p = render(sc, v, o, 32, 2).pic;
        CHECK(sane(p));
        m[ab] = mean3(p);
    }
    INFO("-ab 2 " << m[2] << ", -ab 4 " << m[4] << ", -ab 8 " << m[8]);
    CHECK(m[4] > m[2]);
    CHECK(m[8] >= m[4] * 0.995);
    CHECK(m[8] - m[4] < m[4] - m[2]);
}

TEST_CASE("ambient: a source of radiance 1e6 leaves no bright blotch larger than the cache spacing",
          "[ambient]") {
    // A tiny 1e6 bulb 3 cm from a wall: a hot spot that hemisphere sampling finds by chance. A
    // record that happens to see it is bright; its steep gradient must shrink it to the -ar
    // minimum, so that the blotch it paints is no larger than the cache's own spacing.
    const std::string text =
        "void light hot 0 0 3 1e6 1e6 1e6\nhot sphere bulb 0 0 4 2 3.97 1.5 0.005\n"
        "void plastic w 0 0 5 .5 .5 .5 0 0\n"
        "w polygon floor 0 0 12 0 0 0 4 0 0 4 4 0 0 4 0\n"
        "w polygon ceil 0 0 12 0 0 3 0 4 3 4 4 3 4 0 3\n"
        "w polygon north 0 0 12 0 4 0 4 4 0 4 4 3 0 4 3\n"
        "w polygon south 0 0 12 0 0 0 0 0 3 4 0 3 4 0 0\n"
        "w polygon east 0 0 12 4 0 0 4 0 3 4 4 3 4 4 0\n"
        "w polygon west 0 0 12 0 0 0 0 4 0 0 4 3 0 0 3\n";
    Scene sc = read_scene_text(text, "hot.rad");
    View v = text_view("-vtv -vp 2 0.3 1.5 -vd 0 1 -0.2 -vu 0 0 1 -vh 80 -vv 80");
    RenderOptions ro;
    ro.ab = 1;
    Render out = render(sc, v, ro, 64, 2);
    REQUIRE(sane(out.pic));
    REQUIRE(out.recs.size() > 50);
    // A blotch: a record much brighter than the records around it on the same surface (4 times:
    // at least three quarters of its value from what it found by chance, beyond the 3 x aa
    // uncertainty at which the radius rule acts).
    int outliers = 0, checked = 0;
    for (auto& r : out.recs) {
        std::vector<double> nb;
        for (auto& q : out.recs)
            if (&q != &r && dot(q.n(), r.n()) > 0.9 && length(q.p() - r.p()) < 8 * out.minarad)
                nb.push_back(bright(q.val()));
        if (nb.size() < 5) continue;
        ++checked;
        std::nth_element(nb.begin(), nb.begin() + nb.size() / 2, nb.end());
        const double around = nb[nb.size() / 2];
        if (bright(r.val()) < 4 * around) continue;
        ++outliers;
        INFO("record at " << r.pos[0] << " " << r.pos[1] << " " << r.pos[2] << ": value "
                          << bright(r.val()) << " (around it " << around << "), radius " << r.radius
                          << ", -ar spacing " << out.minarad);
        CHECK(r.radius <= 1.5 * out.minarad);
    }
    INFO(outliers << " outliers among " << checked << " records with neighbours, of "
                  << out.recs.size());
    CHECK(checked > 100);
    CHECK(outliers > 0); // the scene does make them: the test tests something
    CHECK(outliers < 0.1 * checked);
}

TEST_CASE("ambient: -ae and -ai split the indirect light by material", "[ambient]") {
    Scene sc = ref_scene("indirect");
    View v = ref_view("indirect");
    RenderOptions ro;
    ro.ab = 1;
    const double all = mean3(render(sc, v, ro, 48, 2).pic);
    RenderOptions ex = ro, in = ro;
    ex.ae = {"floor_red"};
    in.ai = {"floor_red"};
    Picture pe = render(sc, v, ex, 48, 2).pic, pi = render(sc, v, in, 48, 2).pic;
    // Nothing in view is lit directly: without its ambient the floor is black (-av 0).
    for (int x = 0; x < pe.width; ++x)
        CHECK(pe.px(x, pe.height - 1)[0] == 0);
    CHECK(pi.px(pi.width / 2, pi.height - 1)[0] > 0);
    CHECK(mean3(pe) + mean3(pi) == Approx(all).epsilon(0.03));
    CHECK(mean3(pi) > 0.05 * all);
    CHECK(mean3(pe) > 0.05 * all);
}

TEST_CASE("ambient: -av is used past the last bounce and -aw averages it with computed values",
          "[ambient]") {
    // The furnace of albedo 0.9: at -ab 1 every hemisphere ray ends on the sphere, which returns
    // 0.9 x -av past the last bounce; the pixel reflects 0.9 of that.
    Scene sc = furnace();
    View v = furnace_view();
    RenderOptions ro;
    ro.ab = 1;
    const double base = mean3(render(sc, v, ro, 32, 2).pic);
    RenderOptions av = ro;
    av.av = Color(0.25, 0.25, 0.25);
    const double with_av = mean3(render(sc, v, av, 32, 2).pic);
    CHECK(with_av - base == Approx(0.9 * 0.9 * 0.25).epsilon(0.01));
    // -aw with -av 0: the dumb value is the geometric mean of the values computed so far, which
    // feeds back toward the all-bounce answer (direct + 0.36 x 0.9 / (1 - 0.9) indirect) but
    // cannot pass it.
    RenderOptions aw = ro;
    aw.aw = 10;
    const double with_aw = mean3(render(sc, v, aw, 32, 2).pic);
    const double indirect1 = 0.9 * 1000 * 0.02 * 0.02; // the -ab 1 indirect radiance
    INFO("-ab 1 " << base << ", with -aw " << with_aw);
    CHECK(with_aw - base > 0.1 * indirect1);
    CHECK(with_aw - base < indirect1 * (0.9 / (1 - 0.9) - 1));
}
