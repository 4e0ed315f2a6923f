// octree_file.cpp: stock's octree format (header, magic number, cube, scene file names, object
// count, the pre-ordered tree of object sets, then for a frozen octree the object list) read
// into scene records, and the tree kept for the order stock tests objects in (octree_order.h).
#include "rtrace_core/octree_file.h"

#include "rtrace_core/binary_io.h"
#include "rtrace_core/error.h"
#include "rtrace_core/xform_math.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace rt {
namespace {

bool file_exists(const std::string& p) {
    struct stat st;
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string folder_of(const std::string& path) {
    size_t s = path.rfind('/');
    return s == std::string::npos ? "" : path.substr(0, s + 1);
}

// The records of an unfrozen octree's scene files, in order.
std::vector<RawRecord> read_scene_files(const std::vector<std::string>& files,
                                        const std::string& octree, const LexOptions& lex) {
    std::vector<RawRecord> recs;
    RecordSink keep = [&](RawRecord&& r) { recs.push_back(std::move(r)); };
    for (const auto& f : files) {
        if (f[0] == '!') {
            SourceLoc at{octree, 0};
            std::istringstream ss(run_scene_command(f.substr(1), at, lex.tools_dir));
            lex_scene(ss, octree + ": output of \"" + f + "\"", lex, keep);
            continue;
        }
        std::string path = f;
        if (!file_exists(path) && f[0] != '/' && file_exists(folder_of(octree) + f))
            path = folder_of(octree) + f;
        if (!file_exists(path))
            throw user_error(octree + ": scene file \"" + f +
                             "\" named in the octree not found (here or beside the octree)");
        lex_scene_file(path, lex, keep);
    }
    return recs;
}

bool is_surface_type(const std::string& type) {
    const SceneTypeInfo* t = scene_type_info(type);
    return t && t->surface;
}

} // namespace

bool is_octree_file(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    char head[10] = {0};
    f.read(head, sizeof(head));
    return f.gcount() == 10 && std::string(head, 10) == "#?RADIANCE";
}

void read_octree(const std::string& path, const LexOptions& lex, const RecordSink& sink,
                 OctreeOrder* tree) {
    read_octree_data(read_binary_file(path, "octree"), path, lex, sink, true, tree);
}

void read_octree_data(std::string data, const std::string& name, const LexOptions& lex,
                      const RecordSink& sink, bool scene_files, OctreeOrder* tree) {
    BinReader in(std::move(data), name, "truncated octree");
    bool radiance = false;
    std::vector<std::string> header = in.header(radiance);
    if (!radiance) in.fail("not an octree (no Radiance header)");
    std::string format = header_format(header);
    if (!format.empty() && format != "Radiance_octree")
        in.fail("not an octree (its header says FORMAT=" + format + ")");
    int64_t objsize = in.integer(2) - kOctreeMagic;
    if (objsize <= 0 || objsize > 8)
        in.fail("incompatible octree format (magic number " +
                std::to_string(objsize + kOctreeMagic) + ")");
    const int osz = static_cast<int>(objsize);
    double cube[4]; // origin and size, as stock reads them (atof)
    for (double& c : cube)
        c = std::strtod(in.str().c_str(), nullptr);
    std::vector<std::string> files;
    for (std::string f = in.str(); !f.empty(); f = in.str())
        files.push_back(f);
    const int64_t nobjects = in.integer(osz);
    OctreeOrder order;
    order.read(in, osz, Vec3(cube[0], cube[1], cube[2]), cube[3], "octree");
    const std::vector<int64_t> refs = order.objects();
    std::vector<RawRecord> recs;
    if (files.empty()) {
        recs = read_binary_objects(in, osz);
        if (static_cast<int64_t>(recs.size()) != nobjects)
            in.fail("bad object count (" + std::to_string(recs.size()) + " objects stored, " +
                    std::to_string(nobjects) + " expected)");
    } else {
        if (!scene_files) in.fail("unfrozen octree: its scene files are not read here");
        recs = read_scene_files(files, name, lex);
        if (static_cast<int64_t>(recs.size()) != nobjects)
            in.fail("bad object count (the scene files have " + std::to_string(recs.size()) +
                    " objects, the octree " + std::to_string(nobjects) + "): octree stale?");
    }
    std::vector<char> in_tree(recs.size(), 0);
    for (int64_t r : refs) {
        if (r < 0 || r >= static_cast<int64_t>(recs.size()))
            in.fail("damaged octree (object " + std::to_string(r) + " out of range)");
        in_tree[static_cast<size_t>(r)] = 1;
    }
    for (size_t i = 0; i < recs.size(); ++i) {
        RawRecord& r = recs[i];
        const bool surface = is_surface_type(r.type);
        if (in_tree[i] && !surface)
            in.fail("modifier \"" + r.id + "\" in the tree: octree stale?");
        if (surface && !in_tree[i] && r.type != "source") continue; // not rendered by stock
        r.object = static_cast<int64_t>(i);
        sink(std::move(r));
    }
    if (tree) *tree = std::move(order);
}

} // namespace rt
