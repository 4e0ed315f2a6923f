// scene_test.cpp: the scene language (records, quoting, alias, inherit, redefinition, commands) and
// its errors.
#include "rtrace_core/error.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <utility>

using rt::read_scene_text;

namespace {

std::string error_of(const std::string& text) {
    try {
        read_scene_text(text, "t.rad");
    } catch (const rt::Error& e) {
        return e.what();
    }
    return "";
}

const char* kPlastic = "void plastic red\n0\n0\n5 .7 .1 .1 0 0\n";

} // namespace

TEST_CASE("records, comments and quoted identifiers") {
    auto s = read_scene_text(std::string("# a comment\n") + kPlastic +
                                 "void plastic \"matte grey\" 0 0 5 .5 .5 .5 0 0\n"
                                 "\"matte grey\" sphere \"ball #1\" 0 0 4 0 0 0 1\n"
                                 "red polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n",
                             "t.rad");
    REQUIRE(s.materials.size() == 2);
    REQUIRE(s.surfaces.size() == 2);
    CHECK(s.surfaces[0].name == "ball #1");
    CHECK(s.surfaces[0].mat->name == "matte grey");
    CHECK(s.surfaces[1].normal.z == Approx(1));
    CHECK(s.surfaces[1].area == Approx(0.5));
}

TEST_CASE("words quoted as stock's fgetword: either quote, anywhere in a word") {
    auto s = read_scene_text("void brightfunc pat\n2 '1 - .35*(1 + Px)' .\n0\n0\n"
                             "pat plastic it\"s gr\"ey 0 0 5 .5 .5 .5 0 0\n"
                             "'its grey' sphere 'b\"all'\" 1\" 0 0 4 0 0 0 1\n",
                             "t.rad");
    REQUIRE(s.surfaces.size() == 1);
    CHECK(s.surfaces[0].name == "b\"all 1"); // a quote inside the other kind is kept
    CHECK(s.surfaces[0].mat->name == "its grey");
    CHECK(s.surfaces[0].mat->pattern != nullptr);
    try {
        read_scene_text("void plastic 'open 0 0 5 .5 .5 .5 0 0\n", "q.rad");
        FAIL("no error for an unterminated quote");
    } catch (const rt::Error& e) {
        CHECK(std::string(e.what()) == "q.rad:1: unterminated quoted string");
    }
}

TEST_CASE("redefinition applies to what follows; alias keeps its definition; inherit") {
    auto s = read_scene_text("void plastic paint 0 0 5 0 0 1 0 0\n"
                             "void alias old paint\n"
                             "inherit alias kept paint\n"
                             "paint sphere a 0 0 4 0 0 0 1\n"
                             "void plastic paint 0 0 5 1 1 0 0 0\n"
                             "paint sphere b 0 0 4 3 0 0 1\n"
                             "old sphere c 0 0 4 6 0 0 1\n"
                             "kept sphere d 0 0 4 9 0 0 1\n",
                             "t.rad");
    REQUIRE(s.surfaces.size() == 4);
    CHECK(s.surfaces[0].mat->color.b == 1);
    CHECK(s.surfaces[1].mat->color.r == 1);
    CHECK(s.surfaces[2].mat->color.b == 1);
    CHECK(s.surfaces[3].mat->color.b == 1);
}

TEST_CASE("commands run through the shell with backslash continuation") {
    auto s = read_scene_text(std::string(kPlastic) + "!echo red sphere s 0 0 \\\n 4 1 2 3 0.5\n",
                             "t.rad");
    REQUIRE(s.surfaces.size() == 1);
    CHECK(s.surfaces[0].p0.y == 2);
    CHECK(s.surfaces[0].r0 == 0.5);
}

TEST_CASE("every surface type reads") {
    auto s =
        read_scene_text(std::string(kPlastic) +
                            "red sphere a 0 0 4 0 0 0 1\nred bubble b 0 0 4 0 0 0 9\n"
                            "red cone c 0 0 8 0 0 0 0 0 1 1 0\nred cup d 0 0 8 0 0 0 0 0 1 1 .5\n"
                            "red cylinder e 0 0 7 0 0 0 0 0 1 .3\nred tube f 0 0 7 0 0 0 0 0 1 .3\n"
                            "red ring g 0 0 8 0 0 0 0 0 1 .2 .5\nred source h 0 0 4 0 0 1 .5\n"
                            "red polygon concave 0 0 18 0 0 0 2 0 0 2 2 0 1 1 0 0 2 0 0 1 0\n",
                        "t.rad");
    CHECK(s.surfaces.size() == 9);
    CHECK(s.surfaces[6].r0 == Approx(0.2));
    CHECK(s.surfaces[8].verts.size() == 6);
}

TEST_CASE("errors name file, line and what was wrong") {
    // {scene text, the whole message}
    const std::pair<const char*, const char*> exact[] = {
        {"void plasic m 0 0 5 1 1 1 0 0\n",
         "t.rad:1: unknown type \"plasic\" (did you mean \"plastic\"?)"},
        {"void plastic m 0 0 4 1 1 1 0\n",
         "t.rad:1: plastic \"m\": wrong number of real arguments (4, expected 5)"},
        {"void plastic m 0 0 5 1 x 1 0 0\n", "t.rad:1: bad real argument \"x\" for plastic \"m\""},
        {"void plastic m 0 0 5 1 1\n",
         "t.rad:1: unexpected end of file (missing real argument of the record begun at line 1)"},
        {"\n\nnomat sphere s 0 0 4 0 0 0 1\n",
         "t.rad:3: sphere \"s\": undefined modifier \"nomat\""},
        {"void colorfunc f 4 r g b . 0 0\n",
         "t.rad:1: colorfunc \"f\": expression:1:1: undefined variable \"r\""},
        {"void specfunc f 2 r . 0 0\n", "t.rad:1: type \"specfunc\" (f) is not supported yet"},
        {"void instance i 1 x.oct 0 0\n",
         "t.rad:1: instance \"i\": cannot find octree file \"x.oct\" (as named, on RAYPATH, or "
         "beside t.rad)"},
        {"!exit 3\n", "t.rad:1: command failed (exit status 3): exit 3"},
        {"void alias a nothing\n", "t.rad:1: alias \"a\": undefined modifier \"nothing\""},
        {"void plastic m 0 0 5 1 1 1 0 0\nm sphere s 0 0 4 0 0 0 -1\n",
         "t.rad:2: sphere \"s\": illegal radius -1"},
        // Radiance's number syntax only: strtod() would read these.
        {"void plastic m 0 0 5 0x10 .5 .5 0 0\n", "t.rad:1: bad real argument \"0x10\" for plastic \"m\""},
        {"void plastic m 0 0 5 .5 inf .5 0 0\n", "t.rad:1: bad real argument \"inf\" for plastic \"m\""},
        {"void plastic m 0 0 5 .5 .5 1e 0 0\n", "t.rad:1: bad real argument \"1e\" for plastic \"m\""},
        {"void plastic m 0 0 5 .5 .5 . 0 0\n", "t.rad:1: bad real argument \".\" for plastic \"m\""}};
    for (const auto& [text, message] : exact)
        CHECK(error_of(text) == message);
    CHECK(error_of("!cat /nonexistent/include.rad\n").find("t.rad:1: command failed") == 0);
    CHECK(error_of("void light l 0 0 3 1 1 1\nl cone c 0 0 8 0 0 0 0 0 1 1 0\n")
              .find("illegal material") != std::string::npos);
}

TEST_CASE("the scene reader tells an octree by its header: one without its tree is truncated") {
    const std::string path = "/tmp/qsr_scene_test_" + std::to_string(::getpid()) + ".oct";
    {
        std::ofstream f(path, std::ios::binary);
        f << "#?RADIANCE\noconv cornell.rad\nFORMAT=Radiance_octree\n\n";
    }
    try {
        rt::read_scene({path}, {});
        FAIL("no error");
    } catch (const rt::Error& e) {
        CHECK(std::string(e.what()) == path + ": truncated octree");
        CHECK(e.exit_code() == 1);
    }
    std::remove(path.c_str());
}

TEST_CASE("a missing scene file is a clear error") {
    try {
        rt::read_scene({"/nonexistent/scene.rad"}, {});
        FAIL("no error");
    } catch (const rt::Error& e) {
        CHECK(std::string(e.what()).find("cannot open scene file \"/nonexistent/scene.rad\"") == 0);
        CHECK(e.exit_code() == 1);
    }
}

TEST_CASE("a reflectance or transmittance above 1 is warned of, once, with file and line") {
    auto s = read_scene_text(
        std::string(kPlastic) + "void trans hot\n0\n0\n7 9.8 9.8 9.8 0.05 0 0.6 0.5\n", "t.rad");
    REQUIRE(s.warnings.size() == 1);
    CHECK(s.warnings[0] == "t.rad:5: trans \"hot\": colour 9.8 is above 1, non-physical (light "
                           "grows at every bounce; the render may be slow)");
    // The first argument above 1 is named, for each material type that reflects or transmits.
    CHECK(read_scene_text("void plastic p 0 0 5 .5 .5 .5 1.5 0\n", "t.rad").warnings.at(0) ==
          "t.rad:1: plastic \"p\": specularity 1.5 is above 1, non-physical (light grows at "
          "every bounce; the render may be slow)");
    CHECK(read_scene_text("void trans t 0 0 7 .5 .5 .5 0 0 .6 625\n", "t.rad")
              .warnings.at(0)
              .find("transmitted specular fraction 625 is above 1") != std::string::npos);
    CHECK(read_scene_text("void mirror m 0 0 3 .9 1.2 .9\n", "t.rad")
              .warnings.at(0)
              .find("mirror \"m\": colour 1.2 is above 1") != std::string::npos);
    CHECK(read_scene_text("void glass g 0 0 3 2 2 2\n", "t.rad").warnings.size() == 1);
    CHECK(read_scene_text("void interface i 0 0 8 1 1 1 1.5 .9 1.1 .9 1\n", "t.rad")
              .warnings.at(0)
              .find("outside colour 1.1") != std::string::npos);
}

TEST_CASE("physical materials and bright emitters give no warning") {
    auto s =
        read_scene_text(std::string(kPlastic) + "void metal chrome 0 0 5 1 1 1 1 0.02\n"
                                                "void trans frosted 0 0 7 1 .9 .8 .05 .1 1 1\n"
                                                "void mirror silver 0 0 3 1 1 1\n"
                                                "void glass pane 0 0 4 .96 .96 .96 1.52\n"
                                                "void dielectric crystal 0 0 5 .98 .98 .98 1.5 0\n"
                                                "void light lamp 0 0 3 100 100 100\n"
                                                "void glow sky 0 0 4 2 2 2 0\n"
                                                "void spotlight spot 0 0 7 50 50 50 40 0 0 -1\n",
                        "t.rad");
    CHECK(s.warnings.empty());
}

TEST_CASE("numbers in Radiance's forms read; an empty scene is warned of") {
    auto s = read_scene_text("void plastic m 0 0 5 +.5 5e-1 -0.5E+0 1. 0\n", "t.rad");
    REQUIRE(s.materials.size() == 1);
    CHECK(s.materials[0]->color.g == 0.5);
    CHECK(s.materials[0]->color.b == -0.5);
    CHECK(s.materials[0]->spec == 1);
    CHECK(read_scene_text("# only a comment\n", "e.rad").warnings ==
          std::vector<std::string>{"e.rad: empty file"});
}

TEST_CASE("a scene that includes itself ends at the nesting limit, with the chain") {
    const std::string path = "/tmp/qsr_scene_test_self_" + std::to_string(::getpid()) + ".rad";
    {
        std::ofstream f(path);
        f << "# includes itself\n!cat " << path << "\n";
    }
    try {
        rt::read_scene({path}, {});
        FAIL("no error");
    } catch (const rt::Error& e) {
        const std::string m = e.what();
        CHECK(e.exit_code() == 1);
        CHECK(m.find("!commands nested more than 64 deep (does a file include itself?): " + path +
                     ":2: !cat " + path + ", then its output:2: !cat " + path + " (64 times)") !=
              std::string::npos);
    }
    std::remove(path.c_str());
}

TEST_CASE("messages are printable: control characters and stray bytes escaped") {
    CHECK(rt::printable("plas\rtic") == "plas\\rtic");
    CHECK(rt::printable("a\x01" "b\xff\tc\n") == "a\\x01b\\xff\\tc\\n");
    CHECK(rt::printable("line\nnext", true) == "line\nnext");
    CHECK(rt::printable("caf\xc3\xa9 \xe2\x82\xac") == "caf\xc3\xa9 \xe2\x82\xac"); // UTF-8 kept
    CHECK(rt::printable("\xc3(\xed\xa0\x80") == "\\xc3(\\xed\\xa0\\x80");    // not UTF-8
    CHECK(rt::printable(rt::printable("x\ry")) == rt::printable("x\ry"));
}
