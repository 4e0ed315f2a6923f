// test_guides.h: guides and file names for the selective tests.
#pragma once
#include "selective/guide.h"

#include <string>
#include <unistd.h>

namespace qsr_test {

inline rt::Guide constant_guide(int w, int h, float v) {
    rt::Guide g;
    g.width = w, g.height = h;
    g.v.assign(static_cast<size_t>(w) * h, v);
    return g;
}

// A name for a file of this test process under /tmp.
inline std::string temp_path(const std::string& name) {
    return "/tmp/qsr_selective_test_" + std::to_string(getpid()) + "_" + name;
}

} // namespace qsr_test
