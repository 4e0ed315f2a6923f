// main.cpp (rad2pov): converts a Radiance scene (the types qsr reads) and an rpict view into a POV-Ray 3.7
// scene whose HDR picture is in Radiance's units, so the two renderers can be compared pixel for
// pixel.
//
// usage: rad2pov [rpict options] [-A n] [-W file.ini] scene.rad ... > scene.pov
//
// It takes rpict's command line. The view (-v*), the resolution (-x -y -pa), -ab, -ad, -av, -lr and
// -lw are translated; every other rpict option is accepted and has no POV-Ray counterpart. -A n
// sets the area-light samples along a light's longer side (default 8); -W writes a POV-Ray .ini
// with the resolution and the HDR output settings. docs/scenes.md gives every rule and its
// derivation.
//
// Coordinates: Radiance (x, y, z) -> POV-Ray <x, z, y>. Swapping two axes is a reflection, so a
// right-handed scene becomes the same scene in POV-Ray's left-handed frame; every point, normal and
// camera vector goes through the same map, and the picture is not mirrored.
//
// Units: POV-Ray's diffuse finish gives pigment * diffuse * light colour * attenuation * cos(i),
// and Radiance gives rho / pi * irradiance. With POV-Ray's fade (attenuation 2 / (1 + (d / D)^2),
// which is 2 D^2 / d^2 for d >> D), a light colour of L A / (2 pi D^2) for a flat emitter (radiance
// L, area A; its own cosine comes from a spotlight of tightness 1 aimed along its normal), L r^2 /
// (2 D^2) for a sphere and L Omega / pi for a distant source makes the two pictures equal for
#include "converter.h"

// Lambertian surfaces.
#include "rtrace_core/output_file.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/error.h"
#include "rtrace_core/options.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"
#include "rtrace_core/view.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using rad2pov::Converter;
using rad2pov::Options;

const char* const kTool = "rad2pov";
const char* const kUsage = "usage: rad2pov [rpict options] [-A n] [-W file.ini] scene.rad ...";

void write_new_file(const std::string& path, const std::string& text) {
    rt::OutputFile file(path);
    std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
    if (!f) throw rt::system_error("cannot write \"" + file.temp_path() + "\"");
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = std::fclose(f) == 0 && ok;
    if (!ok) throw rt::system_error("write error on \"" + path + "\"");
    file.commit(false);
}

Options parse(int argc, char** argv) {
    Options o;
    std::vector<std::string> args(argv + 1, argv + argc);
    o.command_line = kTool;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a.empty() || a[0] != '-' || a == "-") {
            o.scenes.push_back(a);
            o.command_line += " " + a;
            continue;
        }
        size_t first = i;
        int n = rt::parse_picture_option(o.pic, args, i);
        if (n < 0) n = rt::parse_render_option(o.render, args, i);
        if (n < 0) {
            auto need = [&]() -> const std::string& {
                if (i + 1 >= args.size())
                    throw rt::user_error("missing value for option " + a);
                return args[i + 1];
            };
            if (a == "-A") {
                auto v = rt::parse_int(need(), 1, 64);
                if (!v)
                    throw rt::user_error("bad area-light sample count \"" + need() + "\" (1 to 64)");
                o.light_samples = static_cast<int>(*v);
                n = 1;
            } else if (a == "-W") {
                o.ini = need();
                n = 1;
            } else {
                throw rt::user_error("command line error at '" + a + "'\n" +
                                     kUsage);
            }
        }
        for (size_t k = first; k <= first + n; ++k)
            o.command_line += " " + args[k];
        i += n;
    }
    if (o.scenes.empty())
        throw rt::user_error(std::string("no scene file given\n") + kUsage);
    if (std::string err = o.pic.view.setup(); !err.empty())
        throw rt::user_error(err);
    if (!o.ini.empty() && rt::file_exists(o.ini))
        throw rt::user_error("output file \"" + o.ini +
                             "\" exists (rad2pov never overwrites)");
    return o;
}

int run(int argc, char** argv) {
    Options o = parse(argc, argv);
    rt::SceneReadOptions so;
    so.tools_dir = rt::executable_dir();
    rt::Scene scene = rt::read_scene(o.scenes, so);
    for (const auto& m : scene.materials)
        if (m->type == rt::MatType::Antimatter)
            throw rt::user_error(m->loc.file, m->loc.line,
                                 "antimatter \"" + m->name + "\" is not converted yet");
    for (auto& w : scene.warnings)
        std::fprintf(stderr, "%s: warning - %s\n", kTool, w.c_str());
    Converter conv(scene, o);
    std::string text = conv.convert();
    if (!o.ini.empty()) {
        int xres = o.pic.xres, yres = o.pic.yres;
        double pa = o.pic.pa;
        rt::normaspect(o.pic.view.aspect(), pa, xres, yres);
        std::ostringstream ini;
        ini << "; POV-Ray settings for a twin made by: " << o.command_line << "\n"
            << "; one ray through each pixel's centre (rpict -ps 1 -pj 0), linear HDR output in "
               "W/sr/m^2\n"
            << "Width=" << xres << "\nHeight=" << yres
            << "\nOutput_File_Type=H\nAntialias=Off\nDisplay=Off\n"
            << "Pause_When_Done=Off\nVerbose=Off\nOutput_Alpha=Off\n";
        write_new_file(o.ini, ini.str());
    }
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
        throw rt::system_error("write error on standard output");
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
