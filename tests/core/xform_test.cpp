// xform_test.cpp: Radiance transforms (xf.c rules), per-type record transforms, and our xform
// against stock xform's expansions of the reference scenes.
#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/xform_math.h"
#include "run_command.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Args = std::vector<std::string>;

rt::Transform xf(const Args& a) {
    return rt::transform_from_args(a);
}

void check_vec(const rt::Vec3& got, const rt::Vec3& want) {
    CHECK(got.x == Approx(want.x).margin(1e-12));
    CHECK(got.y == Approx(want.y).margin(1e-12));
    CHECK(got.z == Approx(want.z).margin(1e-12));
}

rt::RawRecord lex_one(const std::string& text) {
    std::vector<rt::RawRecord> recs;
    std::istringstream in(text);
    rt::lex_scene(in, "test.rad", {}, [&](rt::RawRecord&& r) { recs.push_back(std::move(r)); });
    REQUIRE(recs.size() == 1);
    return recs[0];
}

std::string error_of(rt::RawRecord rec, const rt::RecordXform& x) {
    try {
        rt::transform_record(rec, x);
    } catch (const rt::Error& e) {
        return e.what();
    }
    return "(no error)";
}

// Runs a shell command; returns its standard output and exit status.
using RunResult = qsr_test::CommandResult;
RunResult run(const std::string& cmd) {
    return qsr_test::run_command(cmd);
}

struct Lexed {
    std::vector<std::string> comments;
    std::vector<rt::RawRecord> records;
    std::vector<std::string> commands;
};
Lexed lex_text(const std::string& text, const std::string& name) {
    Lexed l;
    rt::LexOptions opt;
    opt.on_comment = [&](const std::string& c, const rt::SourceLoc&) { l.comments.push_back(c); };
    opt.on_command = [&](const std::string& c, const rt::SourceLoc&) { l.commands.push_back(c); };
    std::istringstream in(text);
    rt::lex_scene(in, name, opt, [&](rt::RawRecord&& r) { l.records.push_back(std::move(r)); });
    return l;
}

const std::string kBin = std::string(QSR_BUILD_DIR) + "/bin";
const std::string kRef = std::string(QSR_TEST_DATA) + "/reference";

} // namespace

TEST_CASE("transform: translation, rotations, scale and mirrors follow xf.c", "[xform]") {
    check_vec(xf({"-t", "1", "2", "3"}).point({1, 1, 1}), {2, 3, 4});
    check_vec(xf({"-rz", "90"}).point({1, 0, 0}), {0, 1, 0});
    check_vec(xf({"-rx", "90"}).point({0, 1, 0}), {0, 0, 1});
    check_vec(xf({"-ry", "90"}).point({0, 0, 1}), {1, 0, 0});
    check_vec(xf({"-rz", "30"}).point({0.8, 0, 0}), {0.8 * std::cos(rt::kPi / 6), 0.4, 0});
    rt::Transform s = xf({"-s", "2.5"});
    check_vec(s.point({1, -2, 4}), {2.5, -5, 10});
    CHECK(s.scale() == 2.5);
    CHECK_FALSE(s.mirrors());
    rt::Transform m = xf({"-mx"});
    check_vec(m.point({1, 2, 3}), {-1, 2, 3});
    CHECK(m.mirrors());
    CHECK_FALSE(xf({"-mx", "-my"}).mirrors());
    CHECK(xf({"-s", "-2"}).mirrors());
    CHECK(xf({"-s", "-2"}).scale() == 2);
    // Vectors rotate and scale but do not move.
    check_vec(xf({"-s", "2", "-rz", "90", "-t", "5", "5", "5"}).vector({1, 0, 0}), {0, 2, 0});
}

TEST_CASE("transform: options apply left to right", "[xform]") {
    check_vec(xf({"-rz", "90", "-t", "1", "0", "0"}).point({1, 0, 0}), {1, 1, 0});
    check_vec(xf({"-t", "1", "0", "0", "-rz", "90"}).point({1, 0, 0}), {0, 2, 0});
    check_vec(xf({"-s", "2", "-t", "1", "0", "0"}).point({1, 0, 0}), {3, 0, 0});
    check_vec(xf({"-t", "1", "0", "0", "-s", "2"}).point({1, 0, 0}), {4, 0, 0});
}

TEST_CASE("transform: -i N repeats the options after it up to the next -i", "[xform]") {
    check_vec(xf({"-i", "3", "-t", "1", "0", "0"}).point({0, 0, 0}), {3, 0, 0});
    check_vec(xf({"-i", "0", "-t", "1", "0", "0"}).point({0, 0, 0}), {0, 0, 0});
    // Once, then twice: translate to (2,0,0), rotate by 180 degrees.
    check_vec(xf({"-t", "1", "0", "0", "-i", "2", "-rz", "90"}).point({1, 0, 0}), {-2, 0, 0});
    // An array element as xform -a writes it: "-i k" groups, "-i 1" closes them.
    rt::Transform grid = xf({"-i", "2", "-t", "0.7", "0", "0", "-i", "1", "-t", "0", "0.8", "0",
                             "-i", "1", "-t", "-1.05", "2.6", "0"});
    check_vec(grid.point({0, 0, 0}), {0.35, 3.4, 0});
    CHECK(xf({"-i", "3", "-s", "2"}).scale() == 8);
}

TEST_CASE("transform: parsing stops at the first argument that is not a whole option", "[xform]") {
    rt::Transform t;
    Args a = {"-t", "1", "2", "x"};
    CHECK(rt::parse_transform(a, 0, t) == 0);
    CHECK(rt::transform_option_problem(a, 0) == "-t needs 3 numbers, found \"1\" \"2\" \"x\"");
    a = {"-rz", "45", "-s", "0", "file.rad"};
    CHECK(rt::parse_transform(a, 0, t) == 2);
    CHECK(rt::transform_option_problem(a, 2) ==
          "-s 0 is not a transform (scale factor must not be zero)");
    a = {"-rz", "45", "scene.rad"};
    CHECK(rt::parse_transform(a, 0, t) == 2);
    a = {"-rq", "45"};
    CHECK(rt::parse_transform(a, 0, t) == 0);
    CHECK(rt::transform_option_problem(a, 0) == "unknown option \"-rq\"");
    a = {"-t", "1", "2", "inf"}; // not a Radiance number
    CHECK(rt::parse_transform(a, 0, t) == 0);
    a = {"-rx"};
    CHECK(rt::transform_option_problem(a, 0) == "-rx needs 1 number (degrees), found none");
    CHECK_THROWS_WITH(xf({"-mw"}), "bad transform: unknown option \"-mw\"");
}

TEST_CASE("transform_record: polygons, spheres, cones and rings", "[xform]") {
    rt::RecordXform x;
    x.xf = xf({"-s", "2", "-t", "1", "0", "0"});
    rt::RawRecord p = lex_one("m polygon p 0 0 9 0 0 0 1 0 0 0 1 0");
    rt::transform_record(p, x);
    CHECK(p.rargs == std::vector<double>{1, 0, 0, 3, 0, 0, 1, 2, 0});
    CHECK(p.rarg_text[3] == "3");

    rt::RawRecord s = lex_one("m sphere s 0 0 4 1 1 1 0.5");
    rt::transform_record(s, x);
    CHECK(s.rargs == std::vector<double>{3, 2, 2, 1});

    rt::RawRecord c = lex_one("m cone c 0 0 8 0 0 0 0 0 1 0.5 0.25");
    rt::transform_record(c, x);
    CHECK(c.rargs == std::vector<double>{1, 0, 0, 1, 0, 2, 1, 0.5});

    rt::RawRecord r = lex_one("m ring r 0 0 8 0 0 1 0 0 1 0 1");
    rt::transform_record(r, x);
    CHECK(r.rargs == std::vector<double>{1, 0, 2, 0, 0, 2, 0, 2}); // normal scales, as stock

    // A source's direction turns but does not move.
    rt::RawRecord src = lex_one("void source sun 0 0 4 1 0 0 0.5");
    rt::RecordXform rot;
    rot.xf = xf({"-rz", "90", "-t", "9", "9", "9"});
    rt::transform_record(src, rot);
    CHECK(src.rargs[0] == Approx(0).margin(1e-15));
    CHECK(src.rargs[1] == Approx(1));
    CHECK(src.rargs[2] == 0);
    CHECK(src.rargs[3] == 0.5);
}

TEST_CASE("transform_record: mirrors reverse polygons; -I inverts surface types", "[xform]") {
    rt::RecordXform mx;
    mx.xf = xf({"-mx"});
    rt::RawRecord p = lex_one("m polygon p 0 0 9 1 0 0 2 0 0 2 1 0");
    rt::transform_record(p, mx);
    CHECK(p.rargs == std::vector<double>{-2, 1, 0, -2, 0, 0, -1, 0, 0});
    rt::RawRecord s = lex_one("m sphere s 0 0 4 1 0 0 1");
    rt::transform_record(s, mx);
    CHECK(s.type == "sphere"); // a mirrored sphere still faces out

    rt::RecordXform inv;
    inv.invert = true;
    rt::RawRecord q = lex_one("m polygon p 0 0 9 1 0 0 2 0 0 2 1 0");
    rt::transform_record(q, inv);
    CHECK(q.rargs == std::vector<double>{2, 1, 0, 2, 0, 0, 1, 0, 0});
    struct {
        const char *from, *to, *args;
    } pairs[] = {{"sphere", "bubble", "4 0 0 0 1"},       {"bubble", "sphere", "4 0 0 0 1"},
                 {"cone", "cup", "8 0 0 0 0 0 1 1 1"},    {"cup", "cone", "8 0 0 0 0 0 1 1 1"},
                 {"cylinder", "tube", "7 0 0 0 0 0 1 1"}, {"tube", "cylinder", "7 0 0 0 0 0 1 1"}};
    for (const auto& pr : pairs) {
        rt::RawRecord r = lex_one(std::string("m ") + pr.from + " x 0 0 " + pr.args);
        rt::transform_record(r, inv);
        CHECK(r.type == pr.to);
    }
    rt::RawRecord ring = lex_one("m ring r 0 0 8 0 0 0 0 0 1 0 1");
    rt::transform_record(ring, inv);
    CHECK(ring.rargs[5] == -1);
    // Mirror and -I together cancel for polygons.
    rt::RecordXform both = mx;
    both.invert = true;
    rt::RawRecord b = lex_one("m polygon p 0 0 9 1 0 0 2 0 0 2 1 0");
    rt::transform_record(b, both);
    CHECK(b.rargs == std::vector<double>{-1, 0, 0, -2, 0, 0, -2, 1, 0});
}

TEST_CASE("transform_record: -n and -m change surfaces only", "[xform]") {
    rt::RecordXform x;
    x.id_prefix = "grid.1";
    x.new_modifier = "gold";
    // What -n and -m make of each record: {record, its modifier and id after}.
    const std::pair<const char*, std::pair<std::string, std::string>> cases[] = {
        {"red sphere ball 0 0 4 0 0 0 1", {"gold", "grid.1.ball"}},
        {"void plastic red 0 0 5 .5 .1 .1 0 0", {"void", "red"}},
        {"void alias post_mat base_red", {"void", "post_mat"}}};
    for (const auto& [text, want] : cases) {
        rt::RawRecord r = lex_one(text);
        rt::transform_record(r, x);
        INFO(text);
        CHECK(r.modifier == want.first);
        CHECK(r.id == want.second);
    }
    rt::RawRecord al = lex_one("void alias post_mat base_red");
    rt::transform_record(al, x);
    CHECK(al.alias_of == "base_red");
    // mist names source surfaces, which -n renamed.
    rt::RawRecord mist = lex_one("void mist fog 2 lamp sun>sky 0 3 .1 .1 .1");
    rt::transform_record(mist, x);
    CHECK(mist.sargs == std::vector<std::string>{"grid.1.lamp", "grid.1.sun>grid.1.sky"});
}

TEST_CASE("transform_record: instances and function patterns get the transform appended",
          "[xform]") {
    rt::RecordXform x;
    x.xf_args = {"-rz", "30", "-t", "1", "2", "0"};
    x.xf = xf(x.xf_args);
    rt::RawRecord inst = lex_one("void instance chair 3 chair.oct -s 2 0 0");
    rt::transform_record(inst, x);
    CHECK(inst.sargs == Args{"chair.oct", "-s", "2", "-i", "1", "-rz", "30", "-t", "1", "2", "0"});
    rt::RawRecord pat = lex_one("void colorfunc wood 4 r g b wood.cal 0 0");
    rt::transform_record(pat, x);
    CHECK(pat.sargs.size() == 12);
    CHECK(pat.sargs[4] == "-i");
    // An array element's transform starts with -i already.
    rt::RecordXform a;
    a.xf_args = {"-i", "2", "-t", "1", "0", "0"};
    a.xf = xf(a.xf_args);
    rt::RawRecord mesh = lex_one("void mesh m 1 m.rtm 0 0");
    rt::transform_record(mesh, a);
    CHECK(mesh.sargs == Args{"m.rtm", "-i", "2", "-t", "1", "0", "0"});
    // Plain materials pass through unchanged, whatever the transform.
    rt::RawRecord plastic = lex_one("void plastic p 0 0 5 .5 .5 .5 .05 .1");
    rt::transform_record(plastic, x);
    CHECK(plastic.rargs == std::vector<double>{.5, .5, .5, .05, .1});
    CHECK(plastic.sargs.empty());
    // glow's radius of influence scales; dielectric transmission is per unit length.
    rt::RecordXform s2;
    s2.xf = xf({"-s", "2"});
    rt::RawRecord glow = lex_one("void glow g 0 0 4 1 1 1 3");
    rt::transform_record(glow, s2);
    CHECK(glow.rargs[3] == 6);
    rt::RawRecord diel = lex_one("void dielectric d 0 0 5 .81 .81 1 1.5 0");
    rt::transform_record(diel, s2);
    CHECK(diel.rargs[0] == Approx(0.9));
    CHECK(diel.rargs[2] == 1);
    CHECK(diel.rargs[3] == 1.5);
}

TEST_CASE("transform_record: errors name the file, line, type and identifier", "[xform]") {
    rt::RecordXform x;
    CHECK(error_of(lex_one("m polygon p 0 0 8 1 2 3 4 5 6 7 8"), x) ==
          "test.rad:1: bad polygon \"p\": 8 real arguments, need a multiple of 3");
    CHECK(error_of(lex_one("m sphere s 0 0 3 1 2 3"), x) ==
          "test.rad:1: bad sphere \"s\": 3 real arguments, need 4");
    CHECK(error_of(lex_one("m sphere s 1 x 0 4 1 2 3 4"), x) ==
          "test.rad:1: bad sphere \"s\": string arguments are not allowed");
    CHECK(error_of(lex_one("void plasic p 0 0 5 1 1 1 0 0"), x) ==
          "test.rad:1: unknown object type \"plasic\" (did you mean \"plastic\"?)");
    CHECK(error_of(lex_one("void qqqqqqq p 0 0 0"), x) ==
          "test.rad:1: unknown object type \"qqqqqqq\"");
}

// Stock `xform NAME.rad`, run in the reference folder, wrote expanded/NAME.rad. Ours must give the
// same records, names and comments, and reals equal to 1e-6 relative.
TEST_CASE("xform binary: reproduces stock expansions of the reference scenes", "[xform][cli]") {
    const char* scenes[] = {"box_plastic", "indirect", "sources", "xform_alias"};
    for (const char* scene : scenes) {
        INFO("scene " << scene);
        RunResult r = run("cd '" + kRef + "' && RAYPATH=. PATH='" + kBin + "':\"$PATH\" xform " +
                          scene + ".rad");
        REQUIRE(r.status == 0);
        std::FILE* f = std::fopen((kRef + "/expanded/" + scene + ".rad").c_str(), "r");
        REQUIRE(f != nullptr);
        std::string want;
        char buf[65536];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0)
            want.append(buf, n);
        std::fclose(f);
        Lexed got = lex_text(r.out, "ours"), ref = lex_text(want, "stock");
        CHECK(got.commands.empty());
        CHECK(got.comments == ref.comments);
        REQUIRE(got.records.size() == ref.records.size());
        for (std::size_t i = 0; i < ref.records.size(); ++i) {
            const rt::RawRecord &g = got.records[i], &w = ref.records[i];
            INFO("record " << i << " " << w.type << " " << w.id);
            CHECK(g.modifier == w.modifier);
            CHECK(g.type == w.type);
            CHECK(g.id == w.id);
            CHECK(g.alias_of == w.alias_of);
            CHECK(g.sargs == w.sargs);
            CHECK(g.iargs == w.iargs);
            REQUIRE(g.rargs.size() == w.rargs.size());
            for (std::size_t k = 0; k < w.rargs.size(); ++k)
                CHECK(g.rargs[k] == Approx(w.rargs[k]).epsilon(1e-6).margin(1e-12));
        }
    }
}

TEST_CASE("xform binary: option and file errors", "[xform][cli]") {
    const std::string xform = "'" + kBin + "/xform'";
    RunResult r = run(xform + " -t 1 2 2>&1 </dev/null");
    CHECK(r.status == 1);
    CHECK(r.out == "xform: fatal - bad argument: -t needs 3 numbers, found \"1\" \"2\"\n");
    r = run(xform + " -rz 10 -n x scene.rad 2>&1");
    CHECK(r.status == 1);
    CHECK(r.out == "xform: fatal - bad argument: option -n must come before the transform\n");
    r = run("cd /tmp && RAYPATH=. " + xform + " -t 1 0 0 qsr_no_such_file.rad 2>&1");
    CHECK(r.status == 2);
    CHECK(r.out ==
          "# xform -t 1 0 0\nxform: fatal - cannot open scene file \"qsr_no_such_file.rad\": "
          "No such file or directory\n");
    r = run("printf 'm polygon p 0 0 4 1 2 3 4\\n' | " + xform + " 2>&1 >/dev/null");
    CHECK(r.status == 1);
    CHECK(r.out == "xform: fatal - standard input:1: bad polygon \"p\": 4 real arguments, need a "
                   "multiple of 3\n");
}
