// scene_helpers.h: what the unit tests of several parts ask of a scene read from text: the error
// it gives, and a material by name.
#pragma once
#include "rtrace_core/error.h"
#include "rtrace_core/scene.h"

#include <catch2/catch.hpp>

#include <string>

namespace qsr_test {

// The error reading the text gives, or "(no error)".
inline std::string read_error(const std::string& text) {
    try {
        rt::read_scene_text(text, "t.rad");
    } catch (const rt::Error& e) {
        return e.what();
    }
    return "(no error)";
}

// The first material of that name (a test fails when there is none).
inline const rt::Material& material(const rt::Scene& s, const std::string& name) {
    for (const auto& m : s.materials)
        if (m->name == name) return *m;
    FAIL("no material " << name);
    throw 0;
}

} // namespace qsr_test
