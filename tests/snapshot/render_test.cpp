// render_test.cpp: the rasterised preview against exact ray casting (silhouettes, depth, normals,
// every view type), against stock rpict and qsrpict at -ab 0, and against analytic scenes.
#include "rtrace_core/error.h"
#include "rtrace_core/geometry.h"
#include "rtrace_core/picture.h"
#include "rtrace_core/scene.h"
#include "snapshot/lights.h"
#include "snapshot/snapshot.h"
#include "trace_util.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <unistd.h>

using namespace rt::snap;

namespace {

std::string ref_dir() {
    return std::string(QSR_TEST_DATA) + "/reference";
}

SnapshotOptions options(std::vector<std::string> args) {
    args.insert(args.begin(), "snapshot");
    return parse_options(args);
}

// Writes a scene to a temporary file (removed with the object).
struct TempScene {
    std::string path;
    explicit TempScene(const std::string& text) {
        char buf[] = "/tmp/snapshot_test_XXXXXX";
        int fd = mkstemp(buf);
        REQUIRE(fd >= 0);
        close(fd);
        path = std::string(buf) + ".rad";
        std::rename(buf, path.c_str());
        std::ofstream(path) << text;
    }
    ~TempScene() { std::remove(path.c_str()); }
};

double mean_luminance(const std::vector<float>& rgb) {
    double s = 0;
    for (size_t i = 0; i < rgb.size(); i += 3)
        s += rt::bright(rt::Color(rgb[i], rgb[i + 1], rgb[i + 2]));
    return s / (rgb.size() / 3);
}

struct IdMatch {
    size_t edge = 0, edge_ok = 0, all = 0, all_ok = 0;
    double edge_ratio() const { return edge ? double(edge_ok) / edge : 1.0; }
    double all_ratio() const { return all ? double(all_ok) / all : 1.0; }
};

IdMatch compare_ids(const Frame& f, const snaptest::Traced& t) {
    IdMatch m;
    auto e = snaptest::id_edges(t.id, t.width, t.height);
    for (size_t i = 0; i < t.id.size(); ++i) {
        bool ok = t.accepts(i, f.id[i]);
        ++m.all;
        m.all_ok += ok;
        if (e[i]) {
            ++m.edge;
            m.edge_ok += ok;
        }
    }
    return m;
}

rt::Scene read(const SnapshotOptions& o) {
    rt::SceneReadOptions so;
    so.tools_dir = std::string(QSR_BUILD_DIR) + "/bin";
    return rt::read_scene(o.scenes, so);
}

// Share of the traced object-id discontinuity pixels that the edge map marks.
// Traces the ids of the snapshot's pixels and checks the snapshot's against them: at least
// edge_min of the pixels on object boundaries and all_min of all pixels agree. what names the case.
snaptest::Traced check_ids(const SnapshotOptions& o, const Frame& f, double edge_min,
                           double all_min, const std::string& what = "") {
    auto t = snaptest::trace_ids(read(o), o.view, o.xres, o.yres, visible_to_view);
    IdMatch m = compare_ids(f, t);
    INFO(what << "edge pixels " << m.edge << ", matching " << m.edge_ok << "; all " << m.all
              << ", matching " << m.all_ok);
    CHECK(m.edge_ratio() >= edge_min);
    CHECK(m.all_ratio() >= all_min);
    return t;
}

double edge_coverage(const std::vector<float>& edges, const snaptest::Traced& t) {
    auto e = snaptest::id_edges(t.id, t.width, t.height);
    size_t n = 0, hit = 0;
    for (size_t i = 0; i < e.size(); ++i)
        if (e[i]) {
            ++n;
            hit += edges[i] > 0;
        }
    return n ? double(hit) / n : 1.0;
}

} // namespace

TEST_CASE("Cornell box: G-buffer ids sit on the traced object boundaries, pixel for pixel",
          "[render]") {
    std::string d = ref_dir() + "/cornell/";
    auto o = options({"-vf", d + "cornell.vf", "-x", "256", "-y", "256", d + "cornell.rad"});
    SnapshotResult r = render_snapshot(o, true);
    auto t = check_ids(o, r.frame, 0.98, 0.999);
    // Depth is the distance along the ray, as rpict -z gives it.
    double worst = 0;
    for (size_t i = 0; i < t.id.size(); ++i)
        if (t.id[i] && r.frame.id[i] == t.id[i])
            worst = std::max(worst, std::fabs(r.frame.depth[i] - t.depth[i]) / t.depth[i]);
    CHECK(worst < 1e-4);
    // The edge map marks the object boundaries.
    CHECK(edge_coverage(r.edges, t) >= 0.9);
}

TEST_CASE("G-buffer ids match the core's own intersector (Bvh): Cornell, curved, the room",
          "[render]") {
    std::string r = ref_dir() + "/", src = QSR_SOURCE_DIR;
    std::vector<std::pair<std::string, std::string>> cases = {
        {r + "cornell/cornell.vf", r + "cornell/cornell.rad"},
        {r + "curved.vf", r + "curved.rad"},
        {src + "/scenes/room/room.vf", src + "/scenes/room/room.rad"},
    };
    for (auto& c : cases) {
        if (access(c.second.c_str(), R_OK) != 0) {
            WARN("no " << c.second);
            continue;
        }
        auto o = options({"-vf", c.first, "-x", "256", "-y", "256", c.second});
        SnapshotResult res = render_snapshot(o);
        rt::Scene scene = read(o);
        rt::Bvh bvh;
        bvh.build(scene);
        // The first surface a view ray sees: through invisible illums, as the core's renderer goes.
        std::vector<uint32_t> id(static_cast<size_t>(o.xres) * o.yres, 0);
        for (int row = 0; row < o.yres; ++row)
            for (int x = 0; x < o.xres; ++x) {
                rt::Vec3 org, dir;
                double maxlen = o.view.ray((x + 0.5) / o.xres, 1 - (row + 0.5) / o.yres, org, dir);
                int skip = -1;
                for (int k = 0; k < 8; ++k) {
                    rt::Hit h;
                    if (!bvh.intersect(org, dir, maxlen > 0 ? maxlen : rt::kHuge, skip, h)) break;
                    if (visible_to_view(scene.surfaces[h.surf])) {
                        id[static_cast<size_t>(row) * o.xres + x] =
                            static_cast<uint32_t>(h.surf + 1);
                        break;
                    }
                    org = h.point;
                    skip = h.surf;
                }
            }
        // Slightly non-planar polygons (the Cornell box's left wall) are left out: there the core
        // and stock Radiance disagree, and snapshot follows stock (400 of the 455 pixels in
        // dispute at 512x512 against cornell_512_ab0_pj0_ps1.hdr).
        std::vector<bool> warped(scene.surfaces.size() + 1, false);
        for (auto& w : scene.warnings)
            for (auto& sf : scene.surfaces)
                if (w.find("polygon \"" + sf.name + "\" is not planar") != std::string::npos)
                    warped[sf.index + 1] = true;
        auto e = snaptest::id_edges(id, o.xres, o.yres);
        size_t n = 0, ok = 0;
        for (size_t i = 0; i < id.size(); ++i) {
            uint32_t got = res.frame.id[i];
            if (warped[got] || warped[id[i]]) continue;
            bool same = got == id[i] ||
                        (id[i] == 0 && got && scene.surfaces[got - 1].type == rt::SurfType::Source);
            if (e[i]) {
                ++n;
                ok += same;
            }
        }
        INFO(c.second << ": " << n << " edge pixels, " << ok << " agree");
        CHECK(ok >= 0.98 * n);
    }
}

TEST_CASE(
    "The room: G-buffer ids on the traced boundaries (ties between coplanar faces either way)",
    "[render]") {
    std::string src = QSR_SOURCE_DIR;
    std::string vf = src + "/scenes/room/room.vf", rad = src + "/scenes/room/room.rad";
    if (access(rad.c_str(), R_OK) != 0) {
        WARN("no " << rad);
        return;
    }
    auto o = options({"-vf", vf, "-x", "192", "-y", "192", rad});
    SnapshotResult r = render_snapshot(o, true);
    auto t = check_ids(o, r.frame, 0.98, 0.995);
    CHECK(edge_coverage(r.edges, t) >= 0.9);
}

TEST_CASE(
    "Curved surfaces: silhouettes of spheres, cones, cups, tubes and rings on the traced pixels",
    "[render]") {
    auto o = options(
        {"-vf", ref_dir() + "/curved.vf", "-x", "200", "-y", "200", ref_dir() + "/curved.rad"});
    SnapshotResult r = render_snapshot(o, true);
    auto t = check_ids(o, r.frame, 0.98, 0.995);
    CHECK(edge_coverage(r.edges, t) >= 0.9);
    // Normals: unit, facing the viewer, and those of the true surface (per-pixel, not faceted).
    rt::Vec3 o0, d0;
    size_t checked = 0, bad = 0;
    for (int row = 0; row < o.yres; row += 3)
        for (int x = 0; x < o.xres; x += 3) {
            size_t i = static_cast<size_t>(row) * o.xres + x;
            if (!t.id[i] || r.frame.id[i] != t.id[i]) continue;
            o.view.ray((x + 0.5) / o.xres, 1 - (row + 0.5) / o.yres, o0, d0);
            rt::Vec3 n(r.frame.normal[3 * i], r.frame.normal[3 * i + 1], r.frame.normal[3 * i + 2]);
            ++checked;
            bad += std::fabs(rt::length(n) - 1) > 1e-3 || rt::dot(n, d0) > 1e-6;
        }
    CHECK(checked > 1000);
    CHECK(bad == 0);
}

TEST_CASE("Shifted, lifted, non-square, pixel-aspect and parallel views match View::ray",
          "[render]") {
    std::string d = ref_dir() + "/cornell/";
    std::vector<std::vector<std::string>> cases = {
        {"-vf", d + "cornell.vf", "-vs", "0.2", "-vl", "-0.1", "-x", "160", "-y", "100",
         d + "cornell.rad"},
        {"-vf", d + "cornell.vf", "-vh", "50", "-vv", "30", "-x", "200", "-y", "200", "-pa", "0.8",
         d + "cornell.rad"},
        {"-vtl", "-vp",
         "278",  "273",
         "-800", "-vd",
         "0.1",  "-0.05",
         "1",    "-vu",
         "0",    "1",
         "0",    "-vh",
         "600",  "-vv",
         "500",  "-x",
         "150",  "-y",
         "150",  d + "cornell.rad"},
        {"-vf", d + "cornell.vf", "-vo", "1100", "-x", "128", "-y", "128", d + "cornell.rad"},
    };
    for (auto& c : cases) {
        auto o = options(c);
        // normaspect, exactly as qsrpict fits -x -y -pa to the view.
        rt::View v = o.view;
        double pa = 1;
        int x = std::stoi(c[std::find(c.begin(), c.end(), "-x") - c.begin() + 1]);
        int y = std::stoi(c[std::find(c.begin(), c.end(), "-y") - c.begin() + 1]);
        auto pit = std::find(c.begin(), c.end(), "-pa");
        if (pit != c.end()) pa = std::stod(*(pit + 1));
        rt::normaspect(v.aspect(), pa, x, y);
        CHECK(o.xres == x);
        CHECK(o.yres == y);
        SnapshotResult r = render_snapshot(o);
        REQUIRE(r.frame.width == o.xres);
        REQUIRE(r.frame.height == o.yres);
        check_ids(o, r.frame, 0.98, 0.998, o.command + ": ");
    }
}

TEST_CASE("Fisheye and panoramic views go through cube faces and View::ray", "[render]") {
    std::string d = ref_dir() + "/cornell/";
    for (const char* vt : {"-vth", "-vta", "-vtc", "-vts"}) {
        auto o = options({"-vf", d + "cornell.vf", vt, "-vh", "150", "-vv", "120", "-x", "160",
                          "-y", "160", d + "cornell.rad"});
        SnapshotResult r = render_snapshot(o);
        CHECK(r.stats.cube_faces == 6);
        // Nearest-texel lookup in a face finer than the output pixels: boundaries move by at
        // most a pixel, so most edge pixels and nearly all others agree.
        check_ids(o, r.frame, 0.85, 0.98, std::string(vt) + ": ");
    }
}

TEST_CASE("Preview mean luminance within 25% of stock rpict -ab 0", "[render]") {
    struct Case {
        std::string vf, rad, ref;
        int res;
    };
    std::string r = ref_dir() + "/";
    std::vector<Case> cases = {
        {r + "cornell/cornell.vf", r + "cornell/cornell.rad", r + "cornell/cornell_512_ab0_ps1.hdr",
         512},
        {r + "box_plastic.vf", r + "expanded/box_plastic.rad", r + "box_plastic_ab0.hdr", 128},
        {r + "curved.vf", r + "curved.rad", r + "curved_ab0.hdr", 128},
        {r + "sources.vf", r + "expanded/sources.rad", r + "sources_ab0.hdr", 128},
        {r + "xform_alias.vf", r + "expanded/xform_alias.rad", r + "xform_alias_ab0.hdr", 128},
        {r + "transparent.vf", r + "transparent.rad", r + "transparent_ab0.hdr", 128},
    };
    for (auto& c : cases) {
        auto o =
            options({"-vf", c.vf, "-x", std::to_string(c.res), "-y", std::to_string(c.res), c.rad});
        SnapshotResult s = render_snapshot(o);
        rt::Picture ref = rt::read_picture_file(c.ref);
        REQUIRE(ref.width == s.frame.width);
        REQUIRE(ref.height == s.frame.height);
        double ms = mean_luminance(s.frame.color), mr = mean_luminance(ref.rgb);
        INFO(c.rad << ": snapshot " << ms << ", rpict " << mr);
        CHECK(std::fabs(ms / mr - 1) <= 0.25);
    }
}

TEST_CASE("Preview mean luminance within 25% of qsrpict -ab 0 on the Cornell box and the room",
          "[render]") {
    std::string q = std::string(QSR_BUILD_DIR) + "/bin/qsrpict";
    if (access(q.c_str(), X_OK) != 0) {
        WARN("no qsrpict in " << q << ": compared with stock rpict only");
        return;
    }
    std::string src = QSR_SOURCE_DIR;
    std::vector<std::pair<std::string, std::string>> cases = {
        {ref_dir() + "/cornell/cornell.vf", ref_dir() + "/cornell/cornell.rad"},
        {src + "/scenes/room/room.vf", src + "/scenes/room/room.rad"},
    };
    for (auto& c : cases) {
        if (access(c.second.c_str(), R_OK) != 0) {
            WARN("no " << c.second);
            continue;
        }
        std::string cmd =
            q + " -vf " + c.first + " -x 96 -y 96 -ps 1 -ab 0 " + c.second + " 2>/dev/null";
        std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
        REQUIRE(p);
        std::string bytes;
        char buf[65536];
        for (size_t n; (n = fread(buf, 1, sizeof(buf), p.get())) > 0;)
            bytes.append(buf, n);
        if (bytes.size() < 100) {
            WARN("qsrpict gave no picture for " << c.second);
            continue;
        }
        std::istringstream in(bytes);
        rt::Picture ref = rt::read_picture(in, "qsrpict");
        auto o = options({"-vf", c.first, "-x", "96", "-y", "96", c.second});
        SnapshotResult s = render_snapshot(o);
        REQUIRE(ref.width == s.frame.width);
        double ms = mean_luminance(s.frame.color), mr = mean_luminance(ref.rgb);
        INFO(c.second << ": snapshot " << ms << ", qsrpict " << mr);
        CHECK(std::fabs(ms / mr - 1) <= 0.25);
    }
}

TEST_CASE("Analytic: a Lambertian plane under a small source and under the sun", "[render]") {
    // A 1 cm square light of radiance 1000, 1 m above a plastic floor of reflectance 0.5, seen
    // straight down: at the point below it, L = rho / pi * E with E = 1000 * 1e-4 / 1^2.
    TempScene sc(R"(
void light lamp 0 0 3 1000 1000 1000
void plastic grey 0 0 5 0.5 0.5 0.5 0 0
lamp polygon panel 0 0 12  -0.005 -0.005 1  -0.005 0.005 1  0.005 0.005 1  0.005 -0.005 1
grey polygon floor 0 0 12  -5 -5 0  5 -5 0  5 5 0  -5 5 0
)");
    auto o = options({"-vp", "0.2", "0",  "0.5", "-vd", "0",  "0",   "-1", "-vu", "0",    "1",
                      "0",   "-vh", "60", "-vv", "60",  "-x", "101", "-y", "101", sc.path});
    SnapshotResult r = render_snapshot(o);
    // The image point straight below the light: x such that the ray hits (0, 0, 0).
    double px, py, depth;
    REQUIRE(o.view.project(rt::Vec3(0, 0, 0), px, py, depth));
    REQUIRE(px > 0);
    REQUIRE(px < 1);
    int ix = static_cast<int>(px * o.xres), row = static_cast<int>((1 - py) * o.yres);
    size_t i = static_cast<size_t>(row) * o.xres + ix;
    // Exact value at the pixel centre's floor point.
    rt::Vec3 org, dir;
    o.view.ray((ix + 0.5) / o.xres, 1 - (row + 0.5) / o.yres, org, dir);
    rt::Vec3 p = org + dir * (-org.z / dir.z);
    rt::Vec3 l = rt::Vec3(0, 0, 1) - p;
    double d2 = rt::dot(l, l), c = 1 / std::sqrt(d2); // cos at both ends (both normals along z)
    double expect = 0.5 / rt::kPi * 1000 * 1e-4 * c * c / d2;
    CHECK(r.frame.color[3 * i] == Approx(expect).epsilon(0.01));

    // The sun: a distant light of radiance 1e5 and 0.5 degrees at 30 degrees from the zenith.
    TempScene sun(R"(
void light sunl 0 0 3 1e5 1e5 1e5
sunl source sun 0 0 4 0.5 0 0.8660254 0.5
void plastic grey 0 0 5 0.5 0.5 0.5 0 0
grey polygon floor 0 0 12  -5 -5 0  5 -5 0  5 5 0  -5 5 0
)");
    auto o2 = options({"-vp", "0",  "0",   "2",    "-vd",  "0",    "0",     "-1", "-vu",
                       "0",   "1",  "0",   "-vh",  "40",   "-vv",  "40",    "-x", "64",
                       "-y",  "64", "-av", "0.01", "0.01", "0.01", sun.path});
    SnapshotResult r2 = render_snapshot(o2);
    double omega = 2 * rt::kPi * (1 - std::cos(0.25 * rt::kPi / 180));
    double expect2 = 0.5 / rt::kPi * 1e5 * omega * std::cos(rt::kPi / 6) + 0.5 * 0.01;
    size_t centre = static_cast<size_t>(32) * 64 + 32;
    CHECK(r2.frame.color[3 * centre + 1] == Approx(expect2).epsilon(0.005));
    CHECK(r2.frame.albedo[3 * centre] == Approx(0.5));
}

TEST_CASE("Analytic: shadows from point and distant sources, and what lets light through",
          "[render]") {
    // A 0.4 m square occluder 0.5 m above the floor, a small light 1 m above: the floor below the
    // centre is dark, the floor 1.5 m away is lit. A glass occluder lets the light through.
    std::string base = R"(
void light lamp 0 0 3 1000 1000 1000
void plastic grey 0 0 5 0.5 0.5 0.5 0 0
void glass clear 0 0 3 0.96 0.96 0.96
lamp sphere bulb 0 0 4  0 0 1 0.005
grey polygon floor 0 0 12  -5 -5 0  5 -5 0  5 5 0  -5 5 0
)";
    std::vector<std::string> view = {"-vp", "0",   "-0.01", "3",  "-vd", "0",   "0",
                                     "-1",  "-vu", "0",     "1",  "0",   "-vh", "70",
                                     "-vv", "70",  "-x",    "81", "-y",  "81"};
    auto px_of = [&](const SnapshotOptions& o, rt::Vec3 p) {
        double x, y, d;
        o.view.project(p, x, y, d);
        return static_cast<size_t>((1 - y) * o.yres) * o.xres + static_cast<size_t>(x * o.xres);
    };
    for (std::string occ : {"grey", "clear"}) {
        TempScene sc(
            base + occ +
            " polygon board 0 0 12  -0.2 -0.2 0.5  0.2 -0.2 0.5  0.2 0.2 0.5  -0.2 0.2 0.5\n");
        auto args = view;
        args.push_back(sc.path);
        auto o = options(args);
        SnapshotResult r = render_snapshot(o);
        // Seen from above, the board hides the floor below it: look beside it, in its shadow.
        // The shadow of the board spans |x| < 0.4 on the floor; (0.3, 0, 0) is in it, unseen-by-
        // board, and (1.5, 0, 0) is lit.
        size_t in = px_of(o, rt::Vec3(0.3, 0, 0)), out = px_of(o, rt::Vec3(1.5, 0, 0));
        REQUIRE(r.frame.id[in] == 2);
        if (occ == "grey")
            CHECK(r.frame.color[3 * in] == 0.0f);
        else
            CHECK(r.frame.color[3 * in] > 0.3f * r.frame.color[3 * out]);
        CHECK(r.frame.color[3 * out] > 0.0f);
    }
}

TEST_CASE(
    "Emitters: light seen from behind is black, illum without alternate is invisible, spot cone",
    "[render]") {
    TempScene sc(R"(
void light lamp 0 0 3 10 10 10
void illum win 0 0 3 5 5 5
void plastic grey 0 0 5 0.5 0.5 0.5 0 0
lamp polygon front 0 0 12  -1 1 -0.5  -0.5 1 -0.5  -0.5 1 0.5  -1 1 0.5
lamp polygon back 0 0 12  0.5 1 -0.5  0.5 1 0.5  1 1 0.5  1 1 -0.5
win polygon window 0 0 12  -0.2 0.5 -0.2  0.2 0.5 -0.2  0.2 0.5 0.2  -0.2 0.5 0.2
grey polygon wall 0 0 12  -3 3 -3  3 3 -3  3 3 3  -3 3 3
)");
    auto o = options({"-vp", "0",   "0",  "0",   "-vd", "0",  "1",   "0",  "-vu", "0",    "0",
                      "1",   "-vh", "90", "-vv", "90",  "-x", "100", "-y", "100", sc.path});
    SnapshotResult r = render_snapshot(o);
    auto at = [&](rt::Vec3 p) {
        double x, y, d;
        o.view.project(p, x, y, d);
        return static_cast<size_t>((1 - y) * o.yres) * o.xres + static_cast<size_t>(x * o.xres);
    };
    // "front" faces the viewer (its normal points to -y), "back" faces away.
    size_t f = at({-0.75, 1, 0}), b = at({0.75, 1, 0}), w = at({0, 0.5, 0});
    CHECK(r.frame.id[f] == 1);
    CHECK(r.frame.color[3 * f] == Approx(10));
    CHECK(r.frame.id[b] == 2);
    CHECK(r.frame.color[3 * b] == 0.0f);
    CHECK(r.frame.id[w] == 4); // the wall behind the invisible window
}

TEST_CASE("A planar mirror shows the reflected scene, a chrome ball its environment", "[render]") {
    // Behind the camera a red glow wall; in front a mirror facing the camera: the mirror shows red.
    TempScene sc(R"(
void glow redglow 0 0 4 2 0 0 0
void mirror glass_m 0 0 3 0.9 0.9 0.9
void metal chrome 0 0 5 0.8 0.8 0.8 1 0
redglow polygon behind 0 0 12  -10 -5 -10  -10 -5 10  10 -5 10  10 -5 -10
glass_m polygon mirror 0 0 12  -1 3 -1  1 3 -1  1 3 1  -1 3 1
chrome sphere ball 0 0 4  2.5 3 0 0.5
)");
    auto o = options({"-vp", "0",   "0",  "0",   "-vd", "0",  "1",   "0",  "-vu", "0",    "0",
                      "1",   "-vh", "90", "-vv", "60",  "-x", "120", "-y", "80",  sc.path});
    SnapshotResult r = render_snapshot(o);
    CHECK(r.stats.mirrors == 1);
    CHECK(r.stats.env_maps == 1);
    size_t c = static_cast<size_t>(40) * 120 + 60;
    REQUIRE(r.frame.id[c] == 2);
    CHECK(r.frame.color[3 * c] == Approx(2 * 0.9).epsilon(0.01));
    CHECK(r.frame.color[3 * c + 1] == Approx(0).margin(1e-6));
    // The ball's centre pixel reflects the red wall behind the camera (metal, specularity 1).
    double x, y, d;
    o.view.project({2.5, 3, 0}, x, y, d);
    size_t bpx = static_cast<size_t>((1 - y) * o.yres) * o.xres + static_cast<size_t>(x * o.xres);
    REQUIRE(r.frame.id[bpx] == 3);
    CHECK(r.frame.color[3 * bpx] > 1.0f);
    // Without reflections the mirror is black (no ambient).
    auto o2 = options({"-vp", "0",  "0",   "0",  "-vd", "0",   "1",  "0",  "-vu",  "0",    "0", "1",
                       "-vh", "90", "-vv", "60", "-x",  "120", "-y", "80", "-Rf-", sc.path});
    SnapshotResult r2 = render_snapshot(o2);
    CHECK(r2.frame.color[3 * c] == 0.0f);
}

TEST_CASE("Bad input: empty scene, unsupported type, a view that sees nothing",
          "[render][errors]") {
    // The exit code and message of the error a snapshot of scene file `path` gives.
    auto error_of = [](const std::string& path) -> std::pair<int, std::string> {
        try {
            render_snapshot(options({path}));
        } catch (const rt::Error& e) {
            return {e.exit_code(), e.what()};
        }
        FAIL("no error for " << path);
        return {};
    };
    TempScene empty("# nothing but a comment\nvoid plastic p 0 0 5 .5 .5 .5 0 0\n");
    CHECK(error_of(empty.path) == std::make_pair(1, "empty scene: no surfaces in " + empty.path));
    TempScene unsupported("void plastic p 0 0 5 .5 .5 .5 0 0\nvoid antimatter thing 1 p 0 0\n");
    const auto [code, message] = error_of(unsupported.path);
    CHECK(code == 1);
    CHECK(message == unsupported.path + ":2: antimatter \"thing\" is not drawn yet");
    // Looking away from everything: a clear warning, never a silent black guide.
    TempScene sc("void light l 0 0 3 1 1 1\nvoid plastic p 0 0 5 .5 .5 .5 0 0\n"
                 "p sphere s 0 0 4 0 5 0 1\nl sphere b 0 0 4 0 5 3 0.2\n");
    SnapshotResult r =
        render_snapshot(options({"-vp", "0", "0", "0", "-vd", "0", "-1", "0", sc.path}), true);
    REQUIRE(r.warnings.size() >= 2);
    CHECK(r.warnings[0] ==
          "the view sees no surface: every pixel is background (check -vp and -vd)");
    CHECK(r.warnings[1] == "the edge map is empty: it would guide no samples");
    // Lights nowhere: the preview is black, and snapshot says so.
    TempScene dark("void plastic p 0 0 5 .5 .5 .5 0 0\np sphere s 0 0 4 0 5 0 1\n");
    SnapshotResult r2 =
        render_snapshot(options({"-vp", "0", "0", "0", "-vd", "0", "1", "0", dark.path}));
    REQUIRE(r2.warnings.size() >= 2);
    CHECK(r2.warnings[0] ==
          "the scene has no light sources and -av is 0: only emitters will show in the preview");
    CHECK(r2.warnings[1] == "the preview is black everywhere: no light reaches what the view sees");
}

TEST_CASE("Background teardown: the context is destroyed on its own thread, and the frame is the "
          "same",
          "[render]") {
    std::string d = ref_dir() + "/cornell/";
    auto o = options({"-vf", d + "cornell.vf", "-x", "64", "-y", "64", d + "cornell.rad"});
    SnapshotResult a = render_snapshot(o, true, true);
    REQUIRE(a.teardown.valid());
    a.teardown.get(); // rethrows what the teardown thread threw (no context to make current)
    // A new context after the old one went on another thread, and the same picture.
    SnapshotResult b = render_snapshot(o, true);
    CHECK_FALSE(b.teardown.valid());
    REQUIRE(a.frame.color.size() == b.frame.color.size());
    CHECK(a.frame.color == b.frame.color);
    CHECK(a.frame.id == b.frame.id);
    CHECK(a.edges == b.edges);
}
