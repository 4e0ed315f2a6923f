// octree_fuzz.cpp: libFuzzer target for the octree and mesh readers: a frozen octree's records
// built into a scene and traced, a mesh's triangles checked against its vertices.
#include "rtrace_core/error.h"
#include "rtrace_core/geometry.h"
#include "rtrace_core/mesh_file.h"
#include "rtrace_core/octree_file.h"
#include "rtrace_core/scene.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        if (bytes.find("FORMAT=Radiance_tmesh") != std::string::npos) {
            rt::MeshData m = rt::read_mesh_data(bytes, "fuzz.rtm");
            for (auto& t : m.tris)
                for (int v : t.v)
                    if (v < 0 || static_cast<size_t>(v) >= m.verts.size()) __builtin_trap();
            return 0;
        }
        std::vector<rt::RawRecord> recs;
        rt::LexOptions lo;
        lo.on_command = [](const std::string&, const rt::SourceLoc&) {
            throw rt::user_error("no commands here");
        };
        rt::read_octree_data(bytes, "fuzz.oct", lo,
                             [&](rt::RawRecord&& r) {
                                 // Instances and meshes would read other files: not here.
                                 if (r.type != "instance" && r.type != "mesh")
                                     recs.push_back(std::move(r));
                             },
                             false);
        rt::SceneReadOptions so;
        so.allow_commands = false;
        rt::Scene scene = rt::scene_from_records(std::move(recs), "fuzz.oct", so);
        rt::Bvh bvh;
        bvh.build(scene);
        const rt::Vec3 c = scene.cube_min + rt::Vec3(0.5, 0.5, 0.5) * scene.cube_size;
        for (int i = 0; i < 6; ++i) {
            rt::Vec3 d;
            d[i % 3] = i < 3 ? 1 : -1;
            rt::Hit h;
            if (bvh.intersect(c, d, 0, -1, h) && !(h.t > 0)) __builtin_trap();
        }
    } catch (const rt::Error&) {
    }
    return 0;
}
