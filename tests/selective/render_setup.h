// render_setup.h: a small scene, its renderer and frame renderer for the selective tests.
#pragma once
#include "rtrace_core/error.h"
#include "rtrace_core/frame.h"
#include "rtrace_core/render.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/view.h"

#include <memory>
#include <string>

namespace qsr_test {

// The inside of a grey sphere (every primary ray hits it), lit by a bulb behind the view, with
// a bright and a dark wall across the middle of the picture (an edge no guide here shows).
inline const char* const kRoom =
    "void plastic grey 0 0 5 .5 .5 .5 0 0\n"
    "void plastic white 0 0 5 .9 .9 .9 0 0\n"
    "void plastic black 0 0 5 .02 .02 .02 0 0\n"
    "void light lamp 0 0 3 50 50 50\n"
    "grey sphere room 0 0 4 0 0 0 20\n"
    "lamp sphere bulb 0 0 4 0 -8 0 1\n"
    "white polygon left 0 0 12 -10 6 -10 0 6 -10 0 6 10 -10 6 10\n"
    "black polygon right 0 0 12 0 6 -10 10 6 -10 10 6 10 0 6 10\n";

struct Setup {
    rt::Scene scene;
    rt::View view;
    std::unique_ptr<rt::Renderer> ren;
    std::unique_ptr<rt::FrameRenderer> frame;
    rt::FrameOptions fo;

    Setup(int w, int h, const rt::RenderOptions& ro = {}, int threads = 2) {
        scene = rt::read_scene_text(kRoom, "room.rad");
        rt::parse_view_string(view, "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 60 -vv 40", "test view");
        if (std::string err = view.setup(); !err.empty()) throw rt::user_error(err);
        ren = std::make_unique<rt::Renderer>(scene, ro);
        fo.xres = w;
        fo.yres = h;
        fo.threads = threads;
        frame = std::make_unique<rt::FrameRenderer>(*ren, view, fo);
    }
};

} // namespace qsr_test
