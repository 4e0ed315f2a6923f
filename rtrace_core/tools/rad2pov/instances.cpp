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
    mat_prefix_ = saved;
    n += obj.scene.instances.size();
    // POV-Ray's union wants two objects; an empty one gets none at all.
    std::string text = n == 0 ? "" : "#declare " + id + " = union {\n" + u.str() +
                                         (n == 1 ? "  sphere { 0, 0 }\n" : "") + "}\n";
    decl_ << text;
    objects_[key] = n == 0 ? "" : id;
    return objects_[key];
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
