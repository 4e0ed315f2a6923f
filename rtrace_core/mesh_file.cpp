// mesh_file.cpp: stock's compiled mesh format (readmesh.c's facts): header, magic number, cube,
// (u,v) limits, an octree of triangle ids (skipped: the renderer builds its own hierarchy), the
// materials, then patches of up to 256 vertices with local, joiner and double-joiner triangles.
#include "rtrace_core/mesh_file.h"

#include "rtrace_core/binary_io.h"
#include "rtrace_core/error.h"
#include "rtrace_core/xform_math.h"

#include <cstdlib>

namespace rt {
namespace {

struct Patch {
    int base = 0; // index of its first vertex in MeshData::verts
    int nverts = 0;
};

struct RawTri {
    int patch;
    int32_t vid[3]; // stock's vertex ids: patch << 8 | local vertex
    int mat;
};

uint32_t u32(int64_t v) {
    return static_cast<uint32_t>(v & 0xffffffff);
}

// One patch: its vertices go straight into `m`, its triangles (ids still encoded) into `tris`.
void read_patch(BinReader& in, int pn, const double uvlim[2][2], bool uv_bounded, MeshData& m,
                std::vector<Patch>& patches, std::vector<RawTri>& tris) {
    const std::string at = "patch " + std::to_string(pn) + ": ";
    int64_t flags = in.integer(1);
    if (!(flags & 1) || (flags & ~int64_t(7))) in.fail(at + "bad patch flags");
    int64_t nv = in.integer(2);
    if (nv <= 0 || nv > 256) in.fail(at + "bad number of patch vertices");
    if ((flags & 4) && !uv_bounded) in.fail(at + "unreferenced uv coordinates");
    Patch p;
    p.base = static_cast<int>(m.verts.size());
    p.nverts = static_cast<int>(nv);
    const double vres = m.cube_size / 4294967296.0;
    for (int64_t i = 0; i < nv; ++i) {
        Vec3 v;
        for (int j = 0; j < 3; ++j)
            v[j] = m.cube_min[j] + (u32(in.integer(4)) + 0.5) * vres;
        m.verts.push_back(v);
    }
    m.normals.resize(m.verts.size());
    m.uv.resize(m.verts.size());
    m.has_uv.resize(m.verts.size());
    if (flags & 2)
        for (int64_t i = 0; i < nv; ++i)
            m.normals[p.base + i] = decode_direction(static_cast<int32_t>(in.integer(4)));
    if (flags & 4)
        for (int64_t i = 0; i < nv; ++i) {
            uint32_t c[2] = {u32(in.integer(4)), u32(in.integer(4))};
            if (!c[0]) continue; // (0, 0) is out of range: no coordinates
            for (int j = 0; j < 2; ++j)
                m.uv[p.base + i][j] =
                    uvlim[0][j] + (uvlim[1][j] - uvlim[0][j]) * (c[j] + 0.5) / 4294967296.0;
            m.has_uv[p.base + i] = 1;
        }
    int64_t nt = in.integer(2);
    if (nt < 0 || nt > 512) in.fail(at + "bad number of local triangles");
    const int32_t hi = pn << 8;
    size_t first = tris.size();
    for (int64_t i = 0; i < nt; ++i) {
        RawTri t{pn, {}, -1};
        for (int j = 0; j < 3; ++j)
            t.vid[j] = hi | static_cast<int32_t>(in.integer(1) & 0xff);
        tris.push_back(t);
    }
    if (in.integer(2) > 1) {
        for (int64_t i = 0; i < nt; ++i)
            tris[first + i].mat = static_cast<int>(in.integer(2));
    } else {
        int sole = static_cast<int>(in.integer(2));
        for (int64_t i = 0; i < nt; ++i)
            tris[first + i].mat = sole;
    }
    int64_t nj1 = in.integer(2);
    if (nj1 < 0 || nj1 > 256) in.fail(at + "bad number of joiner triangles");
    for (int64_t i = 0; i < nj1; ++i) {
        RawTri t{pn, {}, -1};
        t.vid[0] = static_cast<int32_t>(in.integer(4));
        t.vid[1] = hi | static_cast<int32_t>(in.integer(1) & 0xff);
        t.vid[2] = hi | static_cast<int32_t>(in.integer(1) & 0xff);
        t.mat = static_cast<int>(in.integer(2));
        tris.push_back(t);
    }
    int64_t nj2 = in.integer(2);
    if (nj2 < 0 || nj2 > 256) in.fail(at + "bad number of double joiner triangles");
    for (int64_t i = 0; i < nj2; ++i) {
        RawTri t{pn, {}, -1};
        t.vid[0] = static_cast<int32_t>(in.integer(4));
        t.vid[1] = static_cast<int32_t>(in.integer(4));
        t.vid[2] = hi | static_cast<int32_t>(in.integer(1) & 0xff);
        t.mat = static_cast<int>(in.integer(2));
        tris.push_back(t);
    }
    patches.push_back(p);
}

} // namespace

Vec3 decode_direction(int32_t dc) {
    if (!dc) return Vec3();
    // The two smaller components are stored (13 bits each, scaled by DCSCALE), the largest is
    // recovered from unit length; flag bits say which axis is which and the signs.
    constexpr double kScale = 11584.5;
    static const int itab[4][3] = {{1, 0, 2}, {0, 1, 2}, {1, 2, 0}, {0, 2, 1}};
    const int ndx = ((dc & 020) != 0) << 1 | ((dc & 010) != 0);
    double d1 = (dc >> 5 & 0x1fff) / kScale;
    double d2 = (dc >> 18 & 0x1fff) / kScale;
    double der = std::sqrt(std::max(0.0, 1. - d1 * d1 - d2 * d2));
    Vec3 v;
    v[itab[ndx][0]] = d1;
    v[itab[ndx][1]] = d2;
    v[itab[ndx][2]] = der;
    if (dc & 1) v.x = -v.x;
    if (dc & 2) v.y = -v.y;
    if (dc & 4) v.z = -v.z;
    return v;
}

MeshData read_mesh(const std::string& path) {
    return read_mesh_data(read_binary_file(path, "mesh file"), path);
}

MeshData read_mesh_data(std::string data, const std::string& name) {
    BinReader in(std::move(data), name, "truncated mesh file");
    bool radiance = false;
    std::string format = header_format(in.header(radiance));
    if (!radiance) in.fail("not a mesh (no Radiance header)");
    if (format != "Radiance_tmesh")
        in.fail("not a mesh (its header says " + (format.empty() ? "no FORMAT" : "FORMAT=" + format) + ")");
    int64_t objsize = in.integer(2) - kMeshMagic;
    if (objsize <= 0 || objsize > 8)
        in.fail("incompatible mesh format (magic number " + std::to_string(objsize + kMeshMagic) + ")");
    const int osz = static_cast<int>(objsize);
    MeshData m;
    for (int i = 0; i < 3; ++i)
        m.cube_min[i] = std::atof(in.str().c_str());
    m.cube_size = std::atof(in.str().c_str());
    if (!(m.cube_size > 1e-6) || !std::isfinite(m.cube_size)) in.fail("illegal octree bounds in mesh");
    double uvlim[2][2];
    for (int i = 0; i < 2; ++i) {
        uvlim[0][i] = in.real();
        uvlim[1][i] = in.real();
    }
    const bool uv_bounded = uvlim[1][0] - uvlim[0][0] > 1e-6 && uvlim[1][1] - uvlim[0][1] > 1e-6;
    read_octree_tree(in, osz, "mesh octree"); // the mesh's own tree: not needed here
    m.materials = read_binary_objects(in, osz);
    for (auto& r : m.materials) {
        const SceneTypeInfo* t = scene_type_info(r.type);
        if (t && t->surface) in.fail("non-modifier in mesh (" + r.type + " \"" + r.id + "\")");
    }
    int64_t npatches = in.integer(4);
    if (npatches < 0 || npatches > (int64_t(1) << 22)) in.fail("bad number of patches");
    std::vector<Patch> patches;
    std::vector<RawTri> raw;
    // Reserve from the file's size: a vertex takes 12 bytes or more and a face 3 or more, and a
    // mesh has about twice as many faces as vertices (reserved pages never written cost nothing).
    const size_t left = in.size() - in.pos();
    const size_t most_verts = std::min(left / 18, static_cast<size_t>(npatches) * 256);
    patches.reserve(static_cast<size_t>(npatches));
    m.verts.reserve(most_verts);
    raw.reserve(std::min(left / 3, 2 * most_verts + 16));
    for (int64_t p = 0; p < npatches; ++p)
        read_patch(in, static_cast<int>(p), uvlim, uv_bounded, m, patches, raw);
    const int nmats = static_cast<int>(m.materials.size());
    m.tris.reserve(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
        MeshData::Tri t;
        for (int j = 0; j < 3; ++j) {
            int32_t vid = raw[i].vid[j];
            int pn = vid >> 8, local = vid & 0xff;
            if (vid < 0 || pn >= static_cast<int>(patches.size()) || local >= patches[pn].nverts)
                in.fail("patch " + std::to_string(raw[i].patch) + ": triangle vertex index " +
                        std::to_string(vid) + " out of range");
            t.v[j] = patches[pn].base + local;
        }
        if (raw[i].mat != -1 && (raw[i].mat < 0 || raw[i].mat >= nmats))
            in.fail("patch " + std::to_string(raw[i].patch) + ": triangle material " +
                    std::to_string(raw[i].mat) + " out of range");
        t.mat = raw[i].mat;
        m.tris.push_back(t);
    }
    return m;
}

} // namespace rt
