// sparsify.cpp: keeps some pixels of a full picture as a sparse sample picture (test input for
// nconv before qsrpict exists): uniform random, or a quadtree over the picture's own edges.
#include "recon/image_io.h"
#include "recon/sampling.h"
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/picture.h"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

const char* kTool = "sparsify";

[[noreturn]] void usage_error(const std::string& what) {
    throw rt::user_error(what + " (usage: sparsify -R fraction | -Q fraction [-seed n] "
                                "[-o out.hdr [-ow]] picture)");
}

int run(const std::vector<std::string>& a) {
    double fraction = -1;
    bool quadtree = false;
    unsigned seed = 1;
    std::string input, output;
    bool overwrite = false;
    for (size_t i = 1; i < a.size(); ++i) {
        const std::string& s = a[i];
        auto value = [&]() -> std::string { return rt::arg_value(a, i++); };
        if (s == "-R" || s == "-Q") {
            quadtree = s == "-Q";
            std::string v = value();
            fraction = rt::parse_real(v).value_or(-1);
            if (!(fraction > 0 && fraction <= 1)) usage_error("bad fraction \"" + v + "\"");
        } else if (s == "-seed") {
            seed = static_cast<unsigned>(rt::int_arg(a, i++, 1, 0, 2147483647));
        } else if (s == "-o") {
            output = value();
        } else if (s == "-ow") {
            overwrite = true;
        } else if (s.size() > 1 && s[0] == '-') {
            usage_error("unknown option \"" + s + "\"");
        } else if (input.empty()) {
            input = s;
        } else {
            usage_error("more than one input picture");
        }
    }
    if (fraction < 0) usage_error("give -R or -Q");
    if (input.empty()) usage_error("no input picture");
    if (!output.empty() && !overwrite && rt::file_exists(output))
        throw rt::user_error(output + ": output exists (use -ow to replace it)");

    rt::Picture full;
    if (rt::recon::is_radiance_file(input)) {
        full = rt::read_picture_file(input);
    } else {
        rt::recon::Image img = rt::recon::read_image(input);
        full.width = img.width;
        full.height = img.height;
        full.rows_read = img.height;
        full.rgb = std::move(img.rgb);
    }
    std::vector<uint8_t> mask =
        quadtree
            ? rt::recon::quadtree_mask(rt::recon::sobel_edges(full.rgb, full.width, full.height),
                                       full.width, full.height, fraction)
            : rt::recon::random_mask(full.width, full.height, fraction, seed);
    rt::Picture sparse = rt::recon::make_sparse(full, mask);
    const std::string command = rt::join_args(a);
    // The command goes before SAMPLED_PIXELS=, which make_sparse put last.
    sparse.header.lines.insert(sparse.header.lines.end() - 1, command);
    if (output.empty()) {
        std::ios::sync_with_stdio(false);
        rt::write_picture(std::cout, sparse);
    } else {
        rt::write_picture_file(output, sparse);
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
