// qsrmerge.cpp: assembles the tiles of one render (qsrpict -pr) into the whole picture, byte for
// byte, with one header; a missing, doubled, truncated or foreign tile is an error and nothing
// is written (rt/tile_merge.h).
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/tile_merge.h"
#include "rtrace_core/tool_main.h"

#include <fstream>
#include <iostream>

namespace {

int run(const std::vector<std::string>& args) {
    std::string output;
    std::vector<std::string> tiles;
    for (size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "-o") {
            output = rt::arg_value(args, i);
            ++i;
        } else if (args[i].size() > 1 && args[i][0] == '-') {
            throw rt::user_error("unknown option \"" + args[i] +
                                 "\" (usage: qsrmerge [-o picture.hdr] tile.hdr ...)");
        } else {
            tiles.push_back(args[i]);
        }
    }
    if (tiles.empty())
        throw rt::user_error("no tiles given (usage: qsrmerge [-o picture.hdr] tile.hdr ...)");
    if (!output.empty() && rt::file_exists(output))
        throw rt::user_error("output file \"" + output + "\" exists (qsrmerge never overwrites)");
    const rt::TileSet set = rt::check_tiles(tiles); // every tile, before anything is written
    const std::string command = rt::join_args(args);
    if (output.empty()) {
        std::ios::sync_with_stdio(false);
        rt::write_merged(set, command, std::cout);
        std::cout.flush();
        if (!std::cout) throw rt::system_error("error writing standard output");
        return 0;
    }
    rt::OutputFile file(output);
    {
        std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
        rt::write_merged(set, command, out);
        out.close();
        if (!out) throw rt::system_error(output + ": write error");
    }
    file.commit(false);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    return rt::tool_main("qsrmerge", run, argc, argv);
}
