// font_fuzz.cpp: libFuzzer target for the font reader, the three text spacings and the glyph test.
#include "rtrace_core/error.h"
#include "rtrace_core/text_pattern.h"

#include <cstdint>
#include <memory>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // The input's first line is the text, the rest the font.
    std::string in(reinterpret_cast<const char*>(data), size);
    std::size_t nl = in.find('\n');
    std::string line = nl == std::string::npos ? in : in.substr(0, nl);
    std::string font = nl == std::string::npos ? "" : in.substr(nl + 1);
    try {
        auto f = std::make_shared<const rt::Font>(rt::Font::parse(font, "fuzz.fnt"));
        for (double spacing : {0.0, -0.2, 0.15, -3.0, 7.5})
            for (bool given : {false, true}) {
                rt::TextPattern t(f, {line, line + line, ""}, rt::Vec3(0, 0, 0),
                                  rt::Vec3(1, 0.1, 0), rt::Vec3(0.2, -1, 0), given, spacing);
                for (double x = -1; x < 40; x += 1.3)
                    for (double y = -0.5; y < 3.5; y += 0.6)
                        (void)t.foreground(rt::Vec3(x, -y, 0.5));
            }
    } catch (const rt::Error&) {
    }
    return 0;
}
