// octree_file_test.cpp: octrees made by stock oconv (frozen and unfrozen, every object-index size),
// compiled meshes, and instances: what is read, and rays carried into instances.
#include "rtrace_core/binary_io.h"
#include "rtrace_core/error.h"
#include "rtrace_core/instance.h"
#include "rtrace_core/mesh_file.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace {

const std::string kData = QSR_TEST_DATA;

std::vector<rt::RawRecord> octree_records(const std::string& data, const std::string& name) {
    std::vector<rt::RawRecord> out;
    rt::read_octree_data(data, name, {}, [&](rt::RawRecord&& r) { out.push_back(std::move(r)); });
    return out;
}

// Rewrites an octree with another object-index size: the same header, cube, files, tree and
// objects, each index (object count, set sizes and members, modifiers) in `size` bytes.
class Resizer {
  public:
    Resizer(const std::string& in, int size) : in_(in), size_(size) {}
    std::string run() {
        size_t h = in_.find("\n\n") + 2;
        out_ = in_.substr(0, h);
        pos_ = h;
        int old = static_cast<int>(get(2)) - rt::kOctreeMagic;
        put(rt::kOctreeMagic + size_, 2);
        for (int i = 0; i < 4; ++i)
            copy_str();
        bool frozen = true;
        while (copy_str() > 0)
            frozen = false;
        put(get(old), size_);
        for (int pending = 1; pending > 0; --pending) {
            int c = static_cast<unsigned char>(in_[pos_++]);
            out_ += static_cast<char>(c);
            if (c == 2) pending += 8;
            if (c == 1)
                for (int64_t n = get(old), i = -1; i < n; ++i)
                    put(i < 0 ? n : get(old), size_);
        }
        if (!frozen) return out_;
        while (copy_str() > 0) {
        }
        for (;;) {
            int64_t t = get(1);
            put(t, 1);
            if (t == -1) break;
            put(get(old), size_);
            copy_str();
            for (int64_t n = get(2), i = (put(n, 2), 0); i < n; ++i)
                copy_str();
            int64_t n = get(2);
            put(n, 2);
            out_ += in_.substr(pos_, 5 * n);
            pos_ += 5 * n;
        }
        return out_;
    }

  private:
    const std::string& in_;
    int size_;
    std::string out_;
    size_t pos_ = 0;
    int64_t get(int n) {
        int64_t r = static_cast<signed char>(in_[pos_]);
        for (int i = 1; i < n; ++i)
            r = r * 256 + static_cast<unsigned char>(in_[pos_ + i]);
        pos_ += n;
        return r;
    }
    void put(int64_t v, int n) {
        for (int i = n - 1; i >= 0; --i)
            out_ += static_cast<char>((v >> (8 * i)) & 0xff);
    }
    size_t copy_str() {
        size_t z = in_.find('\0', pos_);
        out_ += in_.substr(pos_, z + 1 - pos_);
        size_t len = z - pos_;
        pos_ = z + 1;
        return len;
    }
};

void same_records(const std::vector<rt::RawRecord>& a, const std::vector<rt::RawRecord>& b) {
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        INFO("record " << i << " " << a[i].id);
        CHECK(a[i].type == b[i].type);
        CHECK(a[i].id == b[i].id);
        CHECK(a[i].modifier == b[i].modifier);
        CHECK(a[i].alias_of == b[i].alias_of);
        CHECK(a[i].sargs == b[i].sargs);
        REQUIRE(a[i].rargs.size() == b[i].rargs.size());
        for (size_t k = 0; k < a[i].rargs.size(); ++k) // stored reals carry 31 bits
            CHECK(a[i].rargs[k] == Approx(b[i].rargs[k]).epsilon(1e-9).margin(1e-12));
    }
}

} // namespace

TEST_CASE("octree: a frozen octree holds the records of its scene file, in order") {
    auto oct = octree_records(rt::read_binary_file(kData + "/octrees/cornell_frozen.oct", "o"),
                              "cornell_frozen.oct");
    std::vector<rt::RawRecord> rad;
    rt::lex_scene_file(kData + "/reference/cornell/cornell.rad", {},
                       [&](rt::RawRecord&& r) { rad.push_back(std::move(r)); });
    same_records(oct, rad);
}

TEST_CASE("octree: every object-index size reads the same, frozen and unfrozen") {
    for (const char* f : {"cornell_frozen.oct", "cornell.oct", "xform_alias_frozen.oct"}) {
        const std::string raw = rt::read_binary_file(kData + "/octrees/" + f, "o");
        // The unfrozen one is named as if it lay beside its scene file.
        const std::string name = kData + "/reference/cornell/" + f;
        auto four = octree_records(raw, name);
        REQUIRE(four.size() > 10);
        for (int size : {1, 2, 8}) {
            if (size == 1 && four.size() > 127) continue; // 8-bit indices cannot number them
            INFO(f << " with " << size << "-byte indices");
            same_records(octree_records(Resizer(raw, size).run(), name), four);
        }
    }
}

TEST_CASE("octree: bad octrees are errors naming the file") {
    const std::string raw = rt::read_binary_file(kData + "/octrees/cornell_frozen.oct", "o");
    auto err = [](const std::string& data) {
        try {
            octree_records(data, "x.oct");
        } catch (const rt::Error& e) {
            CHECK(e.exit_code() == 1);
            return std::string(e.what());
        }
        return std::string();
    };
    for (size_t n : {raw.find("\n\n") + 3, raw.size() / 2, raw.size() - 1})
        CHECK(err(raw.substr(0, n)) == "x.oct: truncated octree");
    std::string magic = raw;
    magic[raw.find("\n\n") + 3] = 0; // magic number 256
    CHECK(err(magic) == "x.oct: incompatible octree format (magic number 256)");
    CHECK(err("not an octree") == "x.oct: not an octree (no Radiance header)");
    std::string tree = raw;
    size_t t = raw.find("\n\n") + 2 + 2;
    for (int i = 0; i < 4; ++i)
        t = tree.find('\0', t) + 1;
    tree[t + 1 + 4] = 7; // after the empty file list and the object count: a bad node
    CHECK(err(tree) == "x.oct: damaged octree");
    CHECK_THROWS_WITH(rt::read_octree_data(rt::read_binary_file(kData + "/octrees/cornell.oct", "o"),
                                           "u.oct", {}, [](rt::RawRecord&&) {}, false),
                      "u.oct: unfrozen octree: its scene files are not read here");
}

TEST_CASE("binary: reals and direction codes as stock stores them") {
    rt::BinReader r(std::string("\x5f\xff\xff\xff\x00\x00\x00\x00\x00\x07\xc0\x00\x00\x00\x02", 15),
                    "r", "truncated");
    CHECK(r.real() == Approx(0.75).epsilon(1e-9));
    CHECK(r.real() == 0.0);
    CHECK(r.real() == Approx(-2.0).epsilon(1e-9));
    CHECK_THROWS_WITH(r.real(), "r: truncated");
    for (int32_t code : {0x8, 0x12345678, 0x7ffffff0, 0x0badcafe, 0x1fff << 18 | 0x13})
        CHECK(rt::length(rt::decode_direction(code)) == Approx(1).epsilon(1e-3));
    CHECK(rt::length(rt::decode_direction(0)) == 0);
}

TEST_CASE("mesh: obj2mesh's cab.rtm") {
    rt::MeshData m = rt::read_mesh(kData + "/octrees/cab.rtm");
    CHECK(m.materials.empty());
    REQUIRE(m.tris.size() > 100);
    size_t with_normals = 0;
    for (auto& t : m.tris) {
        CHECK(t.mat == -1);
        for (int v : t.v) REQUIRE((v >= 0 && v < static_cast<int>(m.verts.size())));
    }
    for (size_t i = 0; i < m.verts.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            CHECK(m.verts[i][k] >= m.cube_min[k]);
            CHECK(m.verts[i][k] <= m.cube_min[k] + m.cube_size);
        }
        double l = rt::length(m.normals[i]);
        if (l > 0) ++with_normals;
        CHECK((l == 0 || std::fabs(l - 1) < 1e-3));
    }
    CHECK(with_normals == 0); // its .obj has no vertex normals
    const std::string raw = rt::read_binary_file(kData + "/octrees/cab.rtm", "m");
    CHECK_THROWS_WITH(rt::read_mesh_data(raw.substr(0, raw.size() - 3), "c.rtm"),
                      "c.rtm: truncated mesh file");
    std::string fmt = raw;
    fmt.replace(fmt.find("tmesh"), 5, "tmosh");
    CHECK_THROWS_WITH(rt::read_mesh_data(fmt, "c.rtm"),
                      "c.rtm: not a mesh (its header says FORMAT=Radiance_tmosh)");
}

TEST_CASE("instance: rays reach each placed copy, its transform and its modifier") {
    rt::Scene s = rt::read_scene({kData + "/octrees/instances.rad"}, {});
    REQUIRE(s.instances.size() == 5);
    CHECK(s.instances[0]->obj == s.instances[4]->obj); // one structure per file
    CHECK(s.instances[3]->mod != nullptr);
    CHECK(s.instances[3]->mod->name == "override_blue");
    rt::Bvh bvh;
    bvh.build(s);
    struct Case {
        rt::Vec3 org;
        double t;
        const char* mat;
    };
    // Straight down onto the top of each sphere (centre 0.65 and radius 0.25 in the object).
    for (const Case& c : {Case{{0, 0, 4}, 4 - 0.9, "obj_steel"},
                          Case{{0, 2.5, 5}, 5 - 0.9, "override_blue"},
                          Case{{-2.2, 1, 5}, 5 - 1.5 * 0.9, "obj_steel"}}) {
        rt::Hit h;
        REQUIRE(bvh.intersect(c.org, {0, 0, -1}, 0, -1, h));
        CHECK(h.t == Approx(c.t).epsilon(1e-9));
        CHECK(h.normal.z == Approx(1).epsilon(1e-9));
        CHECK(h.surf >= static_cast<int>(s.surfaces.size()));
        CHECK(std::string(rt::hit_material(s, h)->name) == c.mat);
        CHECK_FALSE(rt::hit_is_flat(s, h));
        // Leaving the instance at its hit point, the ray does not meet the same sphere again.
        rt::Hit again;
        if (bvh.intersect(h.point, {0, 0, 1}, 0, h.surf, again)) CHECK(again.t > 1e-3);
    }
}

namespace {

// A mesh of one triangle (0,0,0) (1,0,0) (0,1,0) in the cube -1..3, with vertex normal codes.
std::string one_triangle(const int32_t codes[3]) {
    std::string m = "#?RADIANCE\nFORMAT=Radiance_tmesh\n\n";
    auto put = [&](int64_t v, int n) {
        for (int i = n - 1; i >= 0; --i)
            m += static_cast<char>((v >> (8 * i)) & 0xff);
    };
    put(rt::kMeshMagic + 4, 2);
    m += std::string("-1\0-1\0-1\0" "4\0", 11);
    m += std::string(20, '\0'); // (u,v) limits: none
    m += '\0';                  // empty octree
    m += '\0';                  // no object types
    put(-1, 1);                 // no materials
    put(1, 4);                  // one patch
    put(3, 1);                  // vertices and normals
    put(3, 2);
    const int64_t q = int64_t(1) << 30; // a quarter of the cube: one unit
    const int64_t xyz[3][3] = {{q, q, q}, {2 * q, q, q}, {q, 2 * q, q}};
    for (auto& v : xyz)
        for (int64_t c : v)
            put(c, 4); // the coordinate is -1 + (c + .5) 4 / 2^32: 0 or 1 within 1e-9
    for (int i = 0; i < 3; ++i)
        put(codes[i], 4);
    put(1, 2);
    m += std::string("\0\1\2", 3);
    put(0, 2); // one material for the patch:
    put(-1, 2); //   void
    put(0, 2);
    put(0, 2);
    return m;
}

} // namespace

TEST_CASE("mesh: smooth shading blends the vertex normals at the hit") {
    const int32_t codes[3] = {0x8, 0x12345678 & ~7, (200 << 5) | (300 << 18) | 010};
    char dir[] = "/tmp/qsr-mesh-XXXXXX";
    REQUIRE(mkdtemp(dir));
    const std::string path = std::string(dir) + "/tri.rtm";
    std::ofstream(path, std::ios::binary) << one_triangle(codes);
    rt::Scene s = rt::read_scene_text("void plastic p 0 0 5 .5 .5 .5 0 0\n"
                                      "p mesh m 1 " + path + "\n0\n0\n", "t.rad");
    rt::Bvh bvh;
    bvh.build(s);
    const double w1 = 0.25, w2 = 0.5; // barycentric weights of vertices 1 and 2
    rt::Vec3 p(w1, w2, 0);
    rt::Hit h;
    REQUIRE(bvh.intersect(p + rt::Vec3(0, 0, 2), {0, 0, -1}, 0, -1, h));
    CHECK(h.t == Approx(2).epsilon(1e-6));
    rt::Vec3 want = rt::decode_direction(codes[0]) * (1 - w1 - w2) +
                    rt::decode_direction(codes[1]) * w1 + rt::decode_direction(codes[2]) * w2;
    rt::normalize(want);
    if (want.z < 0) want = -want; // kept on the side of the face the ray sees
    CHECK(h.normal.x == Approx(want.x).margin(1e-6));
    CHECK(h.normal.y == Approx(want.y).margin(1e-6));
    CHECK(h.normal.z == Approx(want.z).margin(1e-6));
    CHECK(rt::hit_material(s, h)->name == "p");
    CHECK_FALSE(rt::hit_is_flat(s, h));
    std::remove(path.c_str());
    rmdir(dir);
}

TEST_CASE("instance: an instance of an octree of instances, and its modifier over all of them") {
    const std::string dir = kData + "/octrees/";
    for (const char* mod : {"void", "m"}) {
        rt::Scene s = rt::read_scene_text(std::string("void plastic m 0 0 5 .5 .5 .5 0 0\n") + mod +
                                              " instance outer 5 " + dir +
                                              "instances.oct -t 10 0 0\n0\n0\n",
                                          dir + "nest.rad");
        REQUIRE(s.instances.size() == 1);
        REQUIRE(s.instances[0]->obj->scene.instances.size() == 5);
        rt::Bvh bvh;
        bvh.build(s);
        rt::Hit h;
        // inst_d's sphere inside: its own modifier, unless the outer one replaces it
        REQUIRE(bvh.intersect({10, 2.5, 4}, {0, 0, -1}, 0, -1, h));
        CHECK(h.t == Approx(3.1).epsilon(1e-9));
        CHECK(rt::hit_material(s, h)->name == (mod[0] == 'm' ? "m" : "override_blue"));
        REQUIRE(bvh.intersect({10, -4, 0.5}, {0, 0, -1}, 0, -1, h)); // the floor in there
        CHECK(rt::hit_material(s, h)->name == (mod[0] == 'm' ? "m" : "floor_grey"));
        CHECK(rt::hit_is_flat(s, h) == (mod[0] != 'm'));
    }
}
