// output_file_test.cpp: the one atomic writer: nothing at the target until commit, the temporary
// removed when a write is abandoned, and the no-clobber commit refusing an existing file.
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string temp_dir() {
    char t[] = "/tmp/qsr_output_file_XXXXXX";
    REQUIRE(::mkdtemp(t) != nullptr);
    return t;
}

std::string read_all(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

TEST_CASE("OutputFile: the target appears only when committed", "[output_file]") {
    const std::string dir = temp_dir(), path = dir + "/out.png";
    std::string tmp;
    {
        rt::OutputFile f(path);
        tmp = f.temp_path();
        CHECK(tmp.find(dir + "/.tmp-") == 0);
        CHECK(tmp.substr(tmp.size() - 8) == "-out.png"); // the extension is kept
        std::ofstream(tmp) << "pixels";
        CHECK(!rt::file_exists(path));
        f.commit();
    }
    CHECK(read_all(path) == "pixels");
    CHECK(!rt::file_exists(tmp));
    {
        rt::OutputFile f(path);
        tmp = f.temp_path();
        std::ofstream(tmp) << "half";
    } // abandoned: removed, the old file kept
    CHECK(!rt::file_exists(tmp));
    CHECK(read_all(path) == "pixels");
    {
        rt::OutputFile f(path);
        std::ofstream(f.temp_path()) << "new";
        REQUIRE_THROWS_AS(f.commit(false), rt::Error); // never a clobber
        tmp = f.temp_path();
    }
    CHECK(read_all(path) == "pixels");
    CHECK(!rt::file_exists(tmp));
    {
        rt::OutputFile f(path);
        std::ofstream(f.temp_path()) << "replaced";
        f.commit(); // rename replaces (nconv -ow)
    }
    CHECK(read_all(path) == "replaced");
    std::remove(path.c_str());
    ::rmdir(dir.c_str());
}
