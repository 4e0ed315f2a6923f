// converter.h: rad2pov's conversion of a Radiance scene into POV-Ray 3.7 (main.cpp has the rules
// of the conversion): the options it takes, the helpers that write POV-Ray's syntax, and the
// converter, whose instances and meshes are in instances.cpp.
#pragma once
#include "rtrace_core/instance.h"
#include "rtrace_core/options.h"
#include "rtrace_core/scene.h"
#include "rtrace_core/vec.h"

#include <array>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace rad2pov {

struct Options {
    rt::RenderOptions render;
    rt::PictureOptions pic;
    int light_samples = 8; // -A: area-light grid points along the longer side
    std::string ini;       // -i
    std::vector<std::string> scenes;
    std::string command_line;
};

// The handedness flip: Radiance (x, y, z) is POV-Ray <x, z, y>.
rt::Vec3 to_pov(const rt::Vec3& v);
std::string num(double v);
// A POV-Ray vector from a Radiance point or direction (mapped).
std::string pvec(const rt::Vec3& v);
std::string rgb(const rt::Color& c);
// POV-Ray identifiers: letters, digits and underscores, not starting with a digit.
std::string identifier(const std::string& prefix, int index, const std::string& name);
// Ear clipping of a planar outline (counter-clockwise about `normal`), for concave outlines and
// Radiance's seamed polygons with holes as well as convex ones. Returns index triples.
std::vector<std::array<size_t, 3>> triangulate(const std::vector<rt::Vec3>& p,
                                               const rt::Vec3& normal);

class Converter {
  public:
    Converter(const rt::Scene& scene, const Options& opt) : scene_(scene), opt_(opt) {
        fade_ = 1e-4 * scene.cube_size;
    }

    std::string convert();

  private:
    const rt::Scene& scene_;
    const Options& opt_;
    double fade_; // POV-Ray fade_distance D
    std::map<const rt::Material*, std::string> declared_;
    std::ostringstream decl_, body_;
    std::vector<std::string> notes_; // approximations made, written in the header
    std::map<std::string, bool> noted_;

    void note(const std::string& what) {
        if (!noted_[what]) notes_.push_back(what);
        noted_[what] = true;
    }
    std::string material(const rt::Material* m);
    std::string geometry(const rt::Surface& s);
    std::string emitter_texture(const rt::Material& m);
    void surface(const rt::Surface& s);
    void light_for(const rt::Surface& s);
    void distant(const rt::Surface& s);
    std::string camera();
    std::string sky_layers_;
    int sky_count_ = 0;

    // Instances and meshes (instances.cpp): each file's objects declared once as a POV-Ray union
    // (with their materials, or as shapes only for a modifier that replaces them), each placement
    // an object of it with its transform. Materials inside get the file's own prefix.
    std::map<std::pair<const rt::InstanceObject*, bool>, std::string> objects_;
    std::string mat_prefix_ = "M";
    void instance(const rt::Instance& in, std::ostream& out, bool shapes_only);
    std::string declare_object(const rt::InstanceObject& obj, bool shapes_only);
    // A mesh's faces as POV-Ray mesh2 objects, one per material; returns how many it wrote.
    size_t mesh_objects(const rt::TriangleMesh& mesh, bool shapes_only, std::ostream& u);
};

// POV-Ray's matrix for a Radiance transform, in POV-Ray's coordinates.
std::string pov_matrix(const rt::Transform& t);

} // namespace rad2pov
