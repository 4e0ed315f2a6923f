// genbox_test.cpp: our genbox against stock's names and vertex order, with orientation and
// surface area checked analytically for every option.
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"
#include "run_command.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Output {
    int status = -1;
    std::string out;
    std::vector<std::string> comments;
    std::vector<rt::RawRecord> records;
};

// Runs our genbox with `args` and lexes what it writes.
Output genbox(const std::string& args, bool lex = true) {
    Output o;
    const qsr_test::CommandResult r =
        qsr_test::run_command("'" + std::string(QSR_BUILD_DIR) + "/bin/genbox' " + args + " 2>&1");
    o.out = r.out;
    o.status = r.status;
    if (lex && o.status == 0) {
        rt::LexOptions opt;
        opt.on_comment = [&](const std::string& c, const rt::SourceLoc&) {
            o.comments.push_back(c);
        };
        std::istringstream in(o.out);
        rt::lex_scene(in, "genbox", opt,
                      [&](rt::RawRecord&& r) { o.records.push_back(std::move(r)); });
    }
    return o;
}

std::vector<rt::Vec3> vertices(const rt::RawRecord& r) {
    std::vector<rt::Vec3> v;
    for (std::size_t k = 0; k + 2 < r.rargs.size(); k += 3)
        v.push_back({r.rargs[k], r.rargs[k + 1], r.rargs[k + 2]});
    return v;
}

// Newell's normal: its length is twice the polygon's area.
rt::Vec3 area_normal(const std::vector<rt::Vec3>& v) {
    rt::Vec3 n;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const rt::Vec3 &a = v[i], &b = v[(i + 1) % v.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n * 0.5;
}

// Total polygon area, and how many polygons face away from `sign` * (outward from the centre).
struct Faces {
    double area = 0;
    int wrong_way = 0, polygons = 0;
};
Faces check_faces(const Output& o, const rt::Vec3& size, double sign) {
    Faces f;
    rt::Vec3 centre = size * 0.5;
    for (const rt::RawRecord& r : o.records) {
        if (r.type != "polygon") continue;
        ++f.polygons;
        std::vector<rt::Vec3> v = vertices(r);
        rt::Vec3 n = area_normal(v), mid;
        for (const rt::Vec3& p : v)
            mid += p / static_cast<double>(v.size());
        f.area += rt::length(n);
        if (sign * rt::dot(n, mid - centre) <= 0) ++f.wrong_way;
    }
    return f;
}

} // namespace

TEST_CASE("genbox: six polygons named, ordered and placed as stock", "[genbox]") {
    Output o = genbox("cube_yellow cube 0.8 0.8 0.8");
    REQUIRE(o.status == 0);
    CHECK(o.out.rfind(
              "# genbox cube_yellow cube 0.8 0.8 0.8\n\ncube_yellow polygon cube.1540\n0\n0\n12\n",
              0) == 0);
    REQUIRE(o.records.size() == 6);
    const char* names[] = {"cube.1540", "cube.4620", "cube.2310",
                           "cube.3267", "cube.5137", "cube.6457"};
    for (int i = 0; i < 6; ++i) {
        CHECK(o.records[i].id == names[i]);
        CHECK(o.records[i].modifier == "cube_yellow");
        CHECK(o.records[i].type == "polygon");
    }
    // Vertex k is (k&1 ? x : 0, k&2 ? y : 0, k&4 ? z : 0), in the order of the name's digits.
    for (const rt::RawRecord& r : o.records) {
        std::vector<rt::Vec3> v = vertices(r);
        REQUIRE(v.size() == 4);
        for (int i = 0; i < 4; ++i) {
            int code = r.id[5 + i] - '0';
            CHECK(v[i].x == (code & 1 ? 0.8 : 0.0));
            CHECK(v[i].y == (code & 2 ? 0.8 : 0.0));
            CHECK(v[i].z == (code & 4 ? 0.8 : 0.0));
        }
    }
    Faces f = check_faces(o, {0.8, 0.8, 0.8}, 1);
    CHECK(f.wrong_way == 0);
    CHECK(f.area == Approx(6 * 0.64));
}

TEST_CASE("genbox -i: the same faces turned inward", "[genbox]") {
    Output o = genbox("m box 1 2 3 -i");
    REQUIRE(o.status == 0);
    REQUIRE(o.records.size() == 6);
    CHECK(o.records[0].id == "box.1540");
    Faces f = check_faces(o, {1, 2, 3}, -1);
    CHECK(f.wrong_way == 0);
    CHECK(f.area == Approx(2 * (2 + 3 + 6)));
    // Stock 6.1 inverts by moving each vertex to the opposite corner: box.1540 is the far y face.
    CHECK(vertices(o.records[0])[0].y == 2);
}

TEST_CASE("genbox -b: bevelled edges and corners", "[genbox]") {
    const double b = 0.1;
    for (const char* inv : {"", " -i"}) {
        Output o = genbox(std::string("m box 1 2 3 -b 0.1") + inv);
        REQUIRE(o.status == 0);
        REQUIRE(o.records.size() == 6 + 12 + 8);
        CHECK(o.records[0].id == "box.dhgc"); // stock's letters for vertex codes 051 055 054 050
        CHECK(o.records[6].id == "box.NdcM");
        CHECK(o.records[18].id == "box.Mck");
        CHECK(o.records[18].rargs.size() == 9);
        Faces f = check_faces(o, {1, 2, 3}, *inv ? -1 : 1);
        CHECK(f.wrong_way == 0);
        double a = 0.8, bb = 1.8, c = 2.8;
        double flat = 2 * (a * bb + a * c + bb * c);
        double strips = 4 * (a + bb + c) * b * std::sqrt(2.0);
        double corners = 8 * std::sqrt(3.0) / 4 * 2 * b * b;
        CHECK(f.area == Approx(flat + strips + corners));
    }
}

TEST_CASE("genbox -r: cylinders on the edges, spheres at the corners", "[genbox]") {
    Output o = genbox("m box 1 2 3 -r 0.1");
    REQUIRE(o.status == 0);
    REQUIRE(o.records.size() == 6 + 12 + 8);
    Faces f = check_faces(o, {1, 2, 3}, 1);
    CHECK(f.polygons == 6);
    CHECK(f.wrong_way == 0);
    CHECK(f.area == Approx(2 * (0.8 * 1.8 + 0.8 * 2.8 + 1.8 * 2.8)));
    const rt::RawRecord& cyl = o.records[6];
    CHECK(cyl.type == "cylinder");
    CHECK(cyl.id == "box.st"); // vertex codes 070 and 071
    CHECK(cyl.rargs == std::vector<double>{0.1, 0.1, 0.1, 0.9, 0.1, 0.1, 0.1});
    const rt::RawRecord& sph = o.records.back();
    CHECK(sph.type == "sphere");
    CHECK(sph.id == "box.z");
    CHECK(sph.rargs == std::vector<double>{0.9, 1.9, 2.9, 0.1});
}

TEST_CASE("genbox -r with -i or -n: segmented rounding, as flat polygons", "[genbox]") {
    const double r = 0.1, pi = rt::kPi;
    double exact = 2 * (0.8 * 1.8 + 0.8 * 2.8 + 1.8 * 2.8) + 4 * (0.8 + 1.8 + 2.8) * pi / 2 * r +
                   4 * pi * r * r;
    Output in = genbox("m box 1 2 3 -r 0.1 -i");
    REQUIRE(in.status == 0);
    // 32 segments per edge and 4^5 triangles per corner unless -n says otherwise.
    CHECK(in.records.size() == 6 + 12 * 32 + 8 * 1024);
    Faces fi = check_faces(in, {1, 2, 3}, -1);
    CHECK(fi.wrong_way == 0);
    CHECK(fi.area == Approx(exact).epsilon(2e-3));
    CHECK(in.records[0].id == "box.1");

    Output n = genbox("m box 1 2 3 -r 0.1 -n 8");
    REQUIRE(n.status == 0);
    CHECK(n.records.size() == 6 + 12 * 8 + 8 * 64);
    Faces fn = check_faces(n, {1, 2, 3}, 1);
    CHECK(fn.wrong_way == 0);
    CHECK(fn.area == Approx(exact).epsilon(2e-2));
    CHECK(fn.area < exact); // inscribed facets
}

TEST_CASE("genbox -o: Wavefront OBJ with shared vertices", "[genbox]") {
    Output o = genbox("m box 1 1 1 -o", false);
    REQUIRE(o.status == 0);
    std::istringstream in(o.out);
    std::string line;
    int v = 0, f = 0;
    while (std::getline(in, line)) {
        v += line.rfind("v ", 0) == 0;
        f += line.rfind("f ", 0) == 0;
    }
    CHECK(v == 8);
    CHECK(f == 6);
}

TEST_CASE("genbox: bad arguments are one-line errors with exit status 1", "[genbox]") {
    Output o = genbox("m box 1 -2 3");
    CHECK(o.status == 1);
    CHECK(o.out == "genbox: fatal - bad y size \"-2\" (must be a number above 0); usage: genbox "
                   "material name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs]] [-o]\n");
    o = genbox("m box 1 1 1 -r 0.6");
    CHECK(o.status == 1);
    CHECK(o.out == "genbox: fatal - bevel or radius 0.6 is more than half the smallest side 1\n");
    o = genbox("m box 1 1 1 -b x");
    CHECK(o.status == 1);
    CHECK(o.out == "genbox: fatal - bad -b value \"x\" (must be a number above 0)\n");
    o = genbox("m box 1 1");
    CHECK(o.status == 1);
}
