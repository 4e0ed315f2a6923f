// spill_file_test.cpp: the unlinked temporary file of a streamed render (rt::SpillFile): blocks
// read back by offset from any thread, nothing left in the folder, errors for reads past the end.
#include "rtrace_core/error.h"
#include "rtrace_core/spill_file.h"

#include <catch2/catch.hpp>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

size_t entries(const std::string& dir) {
    size_t n = 0;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d))
            n += std::string(e->d_name) != "." && std::string(e->d_name) != "..";
        closedir(d);
    }
    return n;
}

} // namespace

TEST_CASE("a spill file gives back what was appended, from any thread, and leaves nothing behind",
          "[spill_file]") {
    char dir[] = "/tmp/qsr_spill_test_XXXXXX";
    REQUIRE(mkdtemp(dir) != nullptr);
    const char* old = std::getenv("TMPDIR");
    const std::string saved = old ? old : "";
    setenv("TMPDIR", dir, 1);
    {
        rt::SpillFile f("test values");
        REQUIRE(entries(dir) == 0); // unlinked at once
        std::vector<uint64_t> at;
        for (int b = 0; b < 100; ++b) {
            std::vector<int> v(static_cast<size_t>(b) * 37 + 1);
            for (size_t i = 0; i < v.size(); ++i)
                v[i] = b * 100000 + static_cast<int>(i);
            at.push_back(f.append(v.data(), v.size() * sizeof(int)));
        }
        REQUIRE(f.size() == at.back() + (99 * 37 + 1) * sizeof(int));
        std::vector<std::thread> th;
        std::vector<int> bad(4, 0);
        for (int t = 0; t < 4; ++t)
            th.emplace_back([&, t] {
                for (int b = 99 - t; b >= 0; b -= 4) {
                    std::vector<int> v(static_cast<size_t>(b) * 37 + 1);
                    f.read(at[static_cast<size_t>(b)], v.data(), v.size() * sizeof(int));
                    for (size_t i = 0; i < v.size(); ++i)
                        bad[t] += v[i] != b * 100000 + static_cast<int>(i);
                }
            });
        for (auto& t : th)
            t.join();
        REQUIRE(bad == std::vector<int>(4, 0));
        int x = 0;
        REQUIRE_THROWS_AS(f.read(f.size() - 2, &x, sizeof x), rt::Error);
    }
    if (old)
        setenv("TMPDIR", saved.c_str(), 1);
    else
        unsetenv("TMPDIR");
    REQUIRE(entries(dir) == 0);
    rmdir(dir);
    // A folder that cannot take it: a system error naming it.
    setenv("TMPDIR", "/nonexistent/qsr", 1);
    try {
        rt::SpillFile f("test values");
        FAIL("made a file in a missing folder");
    } catch (const rt::Error& e) {
        REQUIRE(e.kind() == rt::ErrorKind::System);
        REQUIRE(std::string(e.what()).find(
                    "cannot make a temporary file for the test values in /nonexistent/qsr") == 0);
    }
    if (old)
        setenv("TMPDIR", saved.c_str(), 1);
    else
        unsetenv("TMPDIR");
}
