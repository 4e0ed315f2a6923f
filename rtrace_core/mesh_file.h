// mesh_file.h: reading compiled meshes made by stock obj2mesh (.rtm): vertices, normals, (u,v),
// triangles with their materials, and the materials the mesh carries.
#pragma once
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <array>
#include <string>
#include <vector>

namespace rt {

struct MeshData {
    std::vector<Vec3> verts;
    std::vector<Vec3> normals;            // zero length where the vertex has no normal
    std::vector<std::array<double, 2>> uv; // meaningful where has_uv
    std::vector<char> has_uv;
    struct Tri {
        std::array<int, 3> v; // indices into verts
        int mat = -1;         // index into materials, -1 = void (the mesh's modifier applies)
    };
    std::vector<Tri> tris;           // in stock's order (patch by patch: local, joiners)
    std::vector<RawRecord> materials; // the mesh's own modifiers
    Vec3 cube_min;
    double cube_size = 0;
};

// Reads a mesh file; every problem is an rt::Error "file: what" (user errors for bad data).
MeshData read_mesh(const std::string& path);
// The same from the file's bytes (fuzzing, tests).
MeshData read_mesh_data(std::string data, const std::string& name);

// Radiance's mesh magic number (obj2mesh writes MESHMAGIC + the size of an object index).
constexpr int kMeshMagic = 1 * 8 + 311;

// decodedir(): the unit vector of a 4-byte direction code (0 = no direction).
Vec3 decode_direction(int32_t code);

} // namespace rt
