// instances.cpp: rad2pov's instances and meshes. Each octree or mesh file becomes one POV-Ray
// declaration (a union of its objects, nested instances included), and each instance an object of
// that declaration under the instance's transform: the file is written once however often it is
// placed, as qsrpict loads it once. A non-void modifier on an instance replaces every material
// inside, as stock: that placement uses the file's shapes alone with the modifier's material.
// Light sources inside an instance light nothing, as stock's: they are seen (emission) only.
#include "converter.h"

#include <ostream>

namespace rad2pov {

std::string pov_matrix(const rt::Transform& t) {
    // Radiance maps row vectors p' = p M; POV-Ray's point is P = p S (S swaps y and z), so its
    // matrix is S M S, written row by row as POV-Ray's matrix <...> takes it (row vectors too).
    static const int swap[4] = {0, 2, 1, 3};
    std::string s = "matrix <";
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j)
            s += (i || j ? ", " : "") + num(t.m[swap[i]][swap[j]]);
    return s + ">";
}

std::string Converter::declare_object(const rt::InstanceObject& obj, bool shapes_only) {
    const auto key = std::make_pair(&obj, shapes_only);
    auto it = objects_.find(key);
    if (it != objects_.end()) return it->second;
    const std::string id = identifier(shapes_only ? "S" : "O", static_cast<int>(objects_.size()),
                                      obj.path.substr(obj.path.find_last_of('/') + 1));
    // Nested declarations first: POV-Ray needs an identifier declared before it is used.
    std::ostringstream u;
    for (const auto& in : obj.scene.instances)
        instance(*in, u, shapes_only);
    const std::string saved = mat_prefix_;
    mat_prefix_ = "M" + std::to_string(objects_.size() + 1) + "_";
    size_t n = 0;
    for (const rt::Surface& s : obj.scene.surfaces) {
        // No distant light inside; a face without a material of its own takes the placement's.
        if (s.type == rt::SurfType::Source || (!s.mat && !shapes_only)) continue;
        u << "  object { " << geometry(s);
        // An emitter is seen and lights nothing (material() gives it emission only).
        if (!shapes_only) u << " material { " << material(s.mat) << " }";
        u << " }\n";
        ++n;
    }
    if (obj.is_mesh) n += mesh_objects(obj.mesh, shapes_only, u);
    mat_prefix_ = saved;
    n += obj.scene.instances.size();
    // POV-Ray's union wants two objects; an empty one gets none at all.
    std::string text = n == 0 ? "" : "#declare " + id + " = union {\n" + u.str() +
                                         (n == 1 ? "  sphere { 0, 0 }\n" : "") + "}\n";
    decl_ << text;
    objects_[key] = n == 0 ? "" : id;
    return objects_[key];
}

size_t Converter::mesh_objects(const rt::TriangleMesh& mesh, bool shapes_only, std::ostream& u) {
    // One mesh2 per material (the faces in the file's order), with the vertices it uses and, where
    // each of them has one, their normals (smooth shading as qsrpict's).
    std::vector<const rt::Material*> mats;
    std::map<const rt::Material*, std::vector<size_t>> faces;
    for (size_t i = 0; i < mesh.tris.size(); ++i) {
        const rt::Material* m = shapes_only ? nullptr : mesh.tris[i].mat;
        if (!shapes_only && !m) continue; // takes the placement's modifier, which is void
        if (!faces.count(m)) mats.push_back(m);
        faces[m].push_back(i);
    }
    for (const rt::Material* m : mats) {
        std::map<int, size_t> slot;
        std::vector<int> used;
        std::ostringstream idx;
        for (size_t f : faces[m]) {
            const auto& t = mesh.tris[f];
            idx << (idx.tellp() > 0 ? ", " : "") << "<";
            for (int k = 0; k < 3; ++k) {
                auto it = slot.emplace(t.v[static_cast<size_t>(k)], used.size()).first;
                if (it->second == used.size()) used.push_back(t.v[static_cast<size_t>(k)]);
                idx << (k ? "," : "") << it->second;
            }
            idx << ">";
        }
        bool smooth = mesh.normals.size() == mesh.verts.size();
        for (int v : used)
            smooth = smooth && rt::length2(mesh.normals[static_cast<size_t>(v)]) > 0;
        u << "  object { mesh2 { vertex_vectors { " << used.size();
        for (int v : used)
            u << ", " << pvec(mesh.verts[static_cast<size_t>(v)]);
        u << " }";
        if (smooth) {
            u << " normal_vectors { " << used.size();
            for (int v : used)
                u << ", " << pvec(mesh.normals[static_cast<size_t>(v)]);
            u << " }";
        }
        u << " face_indices { " << faces[m].size() << ", " << idx.str() << " } }";
        if (m) u << " material { " << material(m) << " }";
        u << " }\n";
    }
    return mats.size();
}

void Converter::instance(const rt::Instance& in, std::ostream& out, bool shapes_only) {
    const bool replace = in.mod != nullptr && !shapes_only;
    const std::string id = declare_object(*in.obj, shapes_only || replace);
    if (id.empty()) return; // nothing in it
    out << "object { " << id << " " << pov_matrix(in.fwd);
    if (replace) out << " material { " << material(in.mod) << " }";
    out << " }  // instance " << in.name << ", " << in.loc.str() << "\n";
}

} // namespace rad2pov
