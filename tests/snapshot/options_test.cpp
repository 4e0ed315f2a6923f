// options_test.cpp: snapshot reads the same scene and view input as qsrpict, checks its options
// before any work, and writes outputs with the names, channels and headers it promises.
#include "rtrace_core/error.h"
#include "rtrace_core/picture.h"
#include "snapshot/outputs.h"
#include "snapshot/snapshot.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace rt::snap;

namespace {

std::string error_of(const std::vector<std::string>& args) {
    try {
        parse_options(args);
    } catch (const rt::Error& e) {
        CHECK(e.exit_code() == 1);
        return e.what();
    }
    return "";
}

std::string cornell() {
    return std::string(QSR_TEST_DATA) + "/reference/cornell/";
}

struct TempDir {
    std::string path;
    TempDir() {
        char buf[] = "/tmp/snapshot_out_XXXXXX";
        path = mkdtemp(buf);
    }
    ~TempDir() { std::system(("rm -rf " + path).c_str()); }
};

} // namespace

TEST_CASE("Options: views, resolution fitted as rpict does, rpict options accepted", "[options]") {
    auto o = parse_options({"snapshot",
                            "-vf",
                            cornell() + "cornell.vf",
                            "-vh",
                            "60",
                            "-vv",
                            "30",
                            "-x",
                            "400",
                            "-y",
                            "400",
                            "-ab",
                            "1",
                            "-ps",
                            "1",
                            "-aa",
                            ".1",
                            "-me",
                            "0",
                            "0",
                            "0",
                            "-bv-",
                            cornell() + "cornell.rad"});
    CHECK(o.view.vp.z == -800);
    CHECK(o.view.horiz == 60);
    rt::View v = o.view;
    double pa = 1;
    int x = 400, y = 400;
    rt::normaspect(v.aspect(), pa, x, y);
    CHECK(o.xres == x);
    CHECK(o.yres == y);
    CHECK(o.yres < 200);
    CHECK(o.ignored.size() == 5);
    auto d = parse_options({"snapshot", "x.rad"});
    CHECK(d.xres == 512);
    CHECK(d.yres == 512);
    CHECK(d.pixel_aspect == 1);
    CHECK(d.edges.threshold == 0.1);
    auto a = parse_options(
        {"snapshot", "-av", "0.1", "0.2", "0.3", "-Es", "g", "-dv-", "-", "more.rad"});
    CHECK(a.render.ambient.g == 0.2);
    CHECK(!a.render.shadows);
    CHECK(!a.edges.luminance);
    CHECK(a.scenes == std::vector<std::string>{"-", "more.rad"});
    CHECK(defaults_text(d).find("-x  512") != std::string::npos);
}

TEST_CASE("Options: errors name the option, before any work", "[options]") {
    CHECK(error_of({"snapshot", "-q", "x.rad"}) == "unknown option \"-q\"");
    CHECK(error_of({"snapshot", "-x", "ten", "x.rad"}) == "bad integer \"ten\" for option -x");
    CHECK(error_of({"snapshot", "-Eb", "16", "x.rad"}) == "option -Eb takes 8 or 32");
    CHECK(error_of({"snapshot", "-Ed", "8", "x.rad"}) ==
          "option -Ed is qsrpict's refinement contrast; snapshot's edge map bits are -Eb");
    CHECK(error_of({"snapshot", "-x"}) == "missing value for option -x");
    CHECK(error_of({"snapshot", "-Es", "q", "x.rad"}) ==
          "option -Es takes l (luminance), g (geometry) or lg, not \"q\"");
    CHECK(error_of({"snapshot", "-vh", "200", "x.rad"}) ==
          "bad view: illegal perspective view size");
    CHECK(error_of({"snapshot", "-z", "z.zbf", "x.rad"}) ==
          "option -z is an rpict option snapshot does not support");
    CHECK(error_of({"snapshot"}) == "no scene files given");
    CHECK(error_of({"snapshot", "-G", "g.tif", "x.rad"}) ==
          "G-buffer \"g.tif\" must be an OpenEXR file (.exr)");
    CHECK(error_of({"snapshot", "-o", "a.hdr", "-E", "a.hdr", "x.rad"}) ==
          "\"a.hdr\" named for two outputs");
    TempDir t;
    std::string existing = t.path + "/old.hdr";
    std::ofstream(existing) << "keep me";
    CHECK(error_of({"snapshot", "-o", existing, "x.rad"}) ==
          "output \"" + existing + "\" exists; snapshot never writes over a file");
}

TEST_CASE("Outputs: RGBE header, G-buffer channels and metadata, 8-bit and float edge maps",
          "[outputs]") {
    TempDir t;
    std::string pv = t.path + "/p.hdr", ed = t.path + "/e.png", ef = t.path + "/e.exr",
                gb = t.path + "/g.exr", tif = t.path + "/p.tif";
    auto o = parse_options({"snapshot", "-vf", cornell() + "cornell.vf", "-x", "64", "-y", "64",
                            "-o", pv, "-E", ed, "-G", gb, cornell() + "cornell.rad"});
    SnapshotResult r = render_snapshot(o);
    write_outputs(o, r);

    rt::Picture p = rt::read_picture_file(pv);
    CHECK(p.width == 64);
    REQUIRE(p.header.lines.size() >= 3);
    CHECK(p.header.lines[0] == o.command);
    CHECK(p.header.get("VIEW").value() == o.view.str().substr(1));
    CHECK(p.header.get("SOFTWARE").value().find("qsr snapshot") == 0);
    // -vf on the preview recovers the view, as with any Radiance picture.
    rt::View back;
    rt::read_view_file(back, pv);
    back.setup();
    CHECK(back.str() == o.view.str());
    // Pixels: as rendered, within RGBE precision (1% of the pixel's largest channel).
    size_t off = 0;
    for (size_t i = 0; i < p.rgb.size(); i += 3) {
        float mx = std::max(r.frame.color[i], std::max(r.frame.color[i + 1], r.frame.color[i + 2]));
        for (int c = 0; c < 3; ++c)
            off += std::fabs(p.rgb[i + c] - r.frame.color[i + c]) > 0.01f * mx + 1e-30f;
    }
    CHECK(off == 0);

    auto in = OIIO::ImageInput::open(gb);
    REQUIRE(in);
    const OIIO::ImageSpec& s = in->spec();
    std::vector<std::string> names(s.channelnames.begin(), s.channelnames.end());
    for (auto& want : gbuffer_channels())
        CHECK(std::count(names.begin(), names.end(), want) == 1);
    CHECK(names.size() == 8);
    CHECK(s.get_string_attribute("view") == o.view.str());
    CHECK(s.get_string_attribute("command") == o.command);
    std::vector<float> px(static_cast<size_t>(s.width) * s.height * s.nchannels);
    REQUIRE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    int cid = static_cast<int>(std::find(names.begin(), names.end(), "id") - names.begin());
    int cz = static_cast<int>(std::find(names.begin(), names.end(), "Z") - names.begin());
    for (size_t i = 0; i < r.frame.id.size(); ++i) {
        CHECK(px[i * s.nchannels + cid] == static_cast<float>(r.frame.id[i]));
        CHECK(px[i * s.nchannels + cz] == r.frame.depth[i]);
    }
    in->close();

    auto e8 = OIIO::ImageInput::open(ed);
    REQUIRE(e8);
    CHECK(e8->spec().format == OIIO::TypeDesc::UINT8);
    CHECK(e8->spec().nchannels == 1);
    e8->close();

    // Float edge map and an OIIO-only format (through the core's OpenImageIO module).
    auto o2 = parse_options({"snapshot", "-vf", cornell() + "cornell.vf", "-x", "64", "-y", "64",
                             "-E", ef, "-o", tif, cornell() + "cornell.rad"});
    SnapshotResult r2 = render_snapshot(o2);
    write_outputs(o2, r2);
    auto e32 = OIIO::ImageInput::open(ef);
    REQUIRE(e32);
    CHECK(e32->spec().format == OIIO::TypeDesc::FLOAT);
    std::vector<float> ev(64 * 64);
    REQUIRE(e32->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, ev.data()));
    CHECK(ev == r2.edges);
    auto ti = OIIO::ImageInput::open(tif);
    REQUIRE(ti);
    CHECK(ti->spec().format == OIIO::TypeDesc::FLOAT);
    CHECK(ti->spec().width == 64);
}
