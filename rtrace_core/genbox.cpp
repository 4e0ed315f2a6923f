// genbox.cpp: generate a Radiance box (parallelepiped), as stock genbox(1): six polygons, or
// bevelled (-b) or rounded (-r) edges, -i for inward normals, -n segments, -o Wavefront .OBJ.
// rt::genbox() (scene_tools.h); the genbox tool and the scene reader call it.
#include "rtrace_core/scene_tools.h"

#include "rtrace_core/error.h"
#include "rtrace_core/scene_lexer.h"
#include "rtrace_core/vec.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace {

const char* const kProgram = "genbox";
const char* const kUsage =
    "usage: genbox material name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs]] [-o]";

struct BoxOptions {
    std::string material, name;
    double size[3] = {0, 0, 0};
    double bevel = 0;   // bevel width, or the radius of rounded edges
    bool round = false; // -r: cylinders and spheres on the edges and corners
    bool invert = false;
    int nsegs = 1;    // -n: flat segments per rounded edge (1: real cylinders and spheres)
    bool obj = false; // -o: .OBJ output
};

// Vertex codes as in stock genbox: bit i (i = 0, 1, 2) picks the far side along axis i, bit i+3
// moves the vertex in from that side by the bevel. Faces are named by the codes of their
// vertices, spelt with this alphabet, so names and vertex order match stock output.
const char kLetters[] = "0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

// The box's faces, each a list of vertex codes, in stock's order.
const int kMajorFaces[6][4] = {{1, 5, 4, 0}, {4, 6, 2, 0}, {2, 3, 1, 0},
                               {3, 2, 6, 7}, {5, 1, 3, 7}, {6, 4, 5, 7}};
const int kMinorFaces[6][4] = {{051, 055, 054, 050}, {064, 066, 062, 060}, {032, 033, 031, 030},
                               {053, 052, 056, 057}, {065, 061, 063, 067}, {036, 034, 035, 037}};
const int kBevelFaces[12][4] = {{031, 051, 050, 030}, {060, 062, 032, 030}, {050, 054, 064, 060},
                                {034, 036, 066, 064}, {037, 057, 056, 036}, {052, 062, 066, 056},
                                {052, 053, 033, 032}, {057, 067, 063, 053}, {061, 031, 033, 063},
                                {065, 067, 037, 035}, {055, 051, 061, 065}, {034, 054, 055, 035}};
const int kBevelCorners[8][3] = {{030, 050, 060}, {051, 031, 061}, {032, 062, 052},
                                 {064, 054, 034}, {036, 056, 066}, {065, 035, 055},
                                 {053, 063, 033}, {037, 067, 057}};
const int kRoundEdges[12][2] = {{070, 071}, {070, 074}, {070, 072}, {073, 071},
                                {073, 072}, {073, 077}, {075, 071}, {075, 074},
                                {075, 077}, {076, 072}, {076, 074}, {076, 077}};

// A flat face for the segmented (-n, -i with -r) and .OBJ output; normals only on rounded parts.
struct Face {
    std::vector<rt::Vec3> p, n;
};

class Box {
  public:
    explicit Box(const BoxOptions& o) : o_(o) {}

    // With -i every vertex moves to the opposite corner, which turns each face inside out
    // (stock 6.1's way of inverting).
    rt::Vec3 vertex(int v) const {
        rt::Vec3 p;
        for (int i = 0; i < 3; ++i) {
            bool far = ((v >> i) & 1) != static_cast<int>(o_.invert);
            if ((v >> (i + 3)) & 1)
                p[i] = far ? o_.size[i] - o_.bevel : o_.bevel;
            else
                p[i] = far ? o_.size[i] : 0.0;
        }
        return p;
    }

    std::string name(std::initializer_list<int> codes) const {
        std::string s = o_.name + ".";
        for (int c : codes)
            s += kLetters[c];
        return s;
    }

    // Quarter cylinder on the edge v0-v1 in `segs` flat strips, swept from one face's normal to
    // the other's.
    void segment_edge(int v0, int v1, int segs, std::vector<Face>& faces) const {
        const double sign = o_.invert ? -1.0 : 1.0;
        rt::Vec3 p0 = vertex(v0), p1 = vertex(v1), axis[2];
        auto outward = [&](int i) { return p1[i] < 0.5 * o_.size[i] ? -o_.bevel : o_.bevel; };
        switch ((v0 ^ v1) & 07) {
        case 01:
            axis[1].y = outward(1);
            axis[0].z = outward(2);
            break;
        case 02:
            axis[0].x = outward(0);
            axis[1].z = outward(2);
            break;
        case 04:
            axis[0].y = outward(1);
            axis[1].x = outward(0);
            break;
        }
        rt::Vec3 off = axis[0];
        const double step = 0.5 * rt::kPi / segs;
        for (int i = 1; i <= segs; ++i) {
            rt::Vec3 next = std::cos(step * i) * axis[0] + std::sin(step * i) * axis[1];
            faces.push_back({{p0 + off, p1 + off, p1 + next, p0 + next},
                             {off * sign, off * sign, next * sign, next * sign}});
            off = next;
        }
    }

    // Octant of a sphere at corner v0, a triangle subdivided `levels` times.
    void segment_corner(int v0, int levels, std::vector<Face>& faces) const {
        rt::Vec3 dir[3];
        for (int i = 0; i < 3; ++i)
            dir[i][i] = ((v0 >> i) & 1) != static_cast<int>(o_.invert) ? 1 : -1;
        switch (v0 & 07) { // keep the triangles' winding outward
        case 0:
        case 3:
        case 5:
        case 6:
            std::swap(dir[0], dir[1]);
            break;
        }
        subdivide(vertex(v0), dir[0], dir[1], dir[2], levels, faces);
    }

  private:
    void subdivide(const rt::Vec3& c, const rt::Vec3& d0, const rt::Vec3& d1, const rt::Vec3& d2,
                   int levels, std::vector<Face>& faces) const {
        if (levels <= 0) {
            const double sign = o_.invert ? -1.0 : 1.0;
            faces.push_back({{c + d0 * o_.bevel, c + d1 * o_.bevel, c + d2 * o_.bevel},
                             {d0 * sign, d1 * sign, d2 * sign}});
            return;
        }
        rt::Vec3 m01 = rt::normalized(d0 + d1), m12 = rt::normalized(d1 + d2),
                 m20 = rt::normalized(d2 + d0);
        subdivide(c, d0, m01, m20, levels - 1, faces);
        subdivide(c, d1, m12, m01, levels - 1, faces);
        subdivide(c, d2, m20, m12, levels - 1, faces);
        subdivide(c, m01, m12, m20, levels - 1, faces);
    }

    const BoxOptions& o_;
};

std::string coords(const rt::Vec3& p) {
    char buf[80];
    std::snprintf(buf, sizeof(buf), "\t%18.12g\t%18.12g\t%18.12g\n", p.x, p.y, p.z);
    return buf;
}

thread_local std::string* g_out = nullptr; // where rt::genbox() writes

void out(const std::string& s) { g_out->append(s); }

// The box's parts in stock's order of generation: flat(vertices, count) for each flat face, and
// rounded() where a rounded box's edges and corners go (between the minor and the major faces).
template <class Flat, class Rounded>
void box_parts(const BoxOptions& o, const Flat& flat, const Rounded& rounded) {
    if (o.bevel > 0)
        for (const auto& f : kMinorFaces)
            flat(f, 4);
    if (o.bevel > 0 && !o.round) {
        for (const auto& f : kBevelFaces)
            flat(f, 4);
        for (const auto& c : kBevelCorners)
            flat(c, 3);
    }
    if (o.bevel > 0 && o.round) rounded();
    if (o.bevel == 0)
        for (const auto& f : kMajorFaces)
            flat(f, 4);
}

// Stock's own Radiance output: polygons, cylinders and spheres named by vertex codes.
void write_radiance(const BoxOptions& o, const Box& box) {
    auto polygon = [&](const int* v, int n) {
        std::string s = "\n" + rt::quote_word(o.material) + " polygon ";
        std::string id = o.name + ".";
        for (int k = 0; k < n; ++k)
            id += kLetters[v[k]];
        s += rt::quote_word(id) + "\n0\n0\n" + std::to_string(3 * n) + "\n";
        for (int k = 0; k < n; ++k)
            s += coords(box.vertex(v[k]));
        out(s);
    };
    char radius[40];
    std::snprintf(radius, sizeof(radius), "\t%18.12g\n", o.bevel);
    box_parts(o, polygon, [&] {
        for (const auto& e : kRoundEdges)
            out("\n" + rt::quote_word(o.material) + " cylinder " +
                rt::quote_word(o.name + "." + kLetters[e[0]] + kLetters[e[1]]) + "\n0\n0\n7\n" +
                coords(box.vertex(e[0])) + coords(box.vertex(e[1])) + radius);
        for (int c = 070; c <= 077; ++c)
            out("\n" + rt::quote_word(o.material) + " sphere " +
                rt::quote_word(o.name + "." + kLetters[c]) + "\n0\n0\n4\n" + coords(box.vertex(c)) +
                radius);
    });
}

// Every face flat, for the segmented and .OBJ output, in stock's order of generation.
std::vector<Face> flat_faces(const BoxOptions& o, const Box& box, int levels) {
    std::vector<Face> faces;
    auto add = [&](const int* v, int n) {
        Face f;
        for (int k = 0; k < n; ++k)
            f.p.push_back(box.vertex(v[k]));
        faces.push_back(f);
    };
    box_parts(o, add, [&] {
        for (const auto& e : kRoundEdges)
            box.segment_edge(e[0], e[1], 1 << levels, faces);
        for (int c = 070; c <= 077; ++c)
            box.segment_corner(c, levels, faces);
    });
    return faces;
}

// Segmented rounding as polygons name.1, name.2, ...: rounded parts first, then the flat faces,
// as stock orders them. Stock also smooths the rounded parts' shading with a texfunc per
// triangle; these are plain flat polygons.
void write_segmented(const BoxOptions& o, const std::vector<Face>& faces) {
    int count = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (const Face& f : faces) {
            if (f.n.empty() != (pass == 1)) continue;
            std::string s = "\n" + rt::quote_word(o.material) + " polygon " +
                            rt::quote_word(o.name + "." + std::to_string(++count)) + "\n0\n0\n" +
                            std::to_string(3 * f.p.size()) + "\n";
            for (const rt::Vec3& p : f.p) {
                char buf[80];
                std::snprintf(buf, sizeof(buf), "\t%18.12g %18.12g %18.12g\n", p.x, p.y, p.z);
                s += buf;
            }
            out(s);
        }
}

// Wavefront .OBJ: shared vertices (joined within 1e-9 of the box size), normals on rounded parts.
void write_obj(const BoxOptions& o, const std::vector<Face>& faces) {
    double tol = 1e-9 * std::max(o.size[0], std::max(o.size[1], o.size[2]));
    std::map<std::tuple<long long, long long, long long>, int> index;
    std::string verts, norms, body;
    int nv = 0, nn = 0;
    char buf[120];
    auto vertex_id = [&](const rt::Vec3& p) {
        auto key = std::make_tuple(std::llround(p.x / tol), std::llround(p.y / tol),
                                   std::llround(p.z / tol));
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        std::snprintf(buf, sizeof(buf), "v %.12g %.12g %.12g\n", p.x, p.y, p.z);
        verts += buf;
        return index[key] = ++nv;
    };
    for (const Face& f : faces) {
        body += "f";
        for (std::size_t k = 0; k < f.p.size(); ++k) {
            int v = vertex_id(f.p[k]);
            if (f.n.empty()) {
                body += " " + std::to_string(v);
                continue;
            }
            rt::Vec3 n = rt::normalized(f.n[k]);
            std::snprintf(buf, sizeof(buf), "vn %.12g %.12g %.12g\n", n.x, n.y, n.z);
            norms += buf;
            body += " " + std::to_string(v) + "//" + std::to_string(++nn);
        }
        body += "\n";
    }
    out(verts + norms + "usemtl " + o.material + "\ng " + o.name + "\n" + body);
}

std::string real_text(double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
}

bool parse_real(const char* s, double& v) {
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

BoxOptions parse_args(int argc, const std::vector<std::string>& argv) {
    BoxOptions o;
    if (argc < 6) throw rt::user_error("too few arguments; " + std::string(kUsage));
    o.material = argv[1];
    o.name = argv[2];
    static const char* const axis[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
        if (!parse_real(argv[3 + i].c_str(), o.size[i]) || o.size[i] <= 0)
            throw rt::user_error(std::string("bad ") + axis[i] + " size \"" + argv[3 + i] +
                                 "\" (must be a number above 0); " + kUsage);
    for (int i = 6; i < argc; ++i) {
        std::string a = argv[i];
        auto value = [&](const char* what) {
            if (i + 1 >= argc) throw rt::user_error(a + " needs " + what + "; " + kUsage);
            return argv[++i].c_str();
        };
        if (a == "-i") {
            o.invert = true;
        } else if (a == "-o") {
            o.obj = true;
        } else if (a == "-r" || a == "-b") {
            const char* v = value(a == "-r" ? "a radius" : "a bevel width");
            if (!parse_real(v, o.bevel) || o.bevel <= 0)
                throw rt::user_error("bad " + a + " value \"" + v +
                                     "\" (must be a number above 0)");
            if (a == "-r") o.round = true; // as stock, a later -b keeps the rounding
        } else if (a == "-n") {
            const char* v = value("a segment count");
            char* end = nullptr;
            long n = std::strtol(v, &end, 10);
            if (*end != '\0' || end == v || n <= 0 || n > 1 << 20)
                throw rt::user_error("bad -n value \"" + std::string(v) +
                                     "\" (must be a count above 0)");
            o.nsegs = static_cast<int>(n);
        } else {
            throw rt::user_error("unknown option \"" + a + "\"; " + kUsage);
        }
    }
    double smallest = std::min(o.size[0], std::min(o.size[1], o.size[2]));
    if (2 * o.bevel > smallest)
        throw rt::user_error("bevel or radius " + real_text(o.bevel) +
                             " is more than half the smallest side " + real_text(smallest));
    return o;
}

} // namespace

namespace rt {

void genbox(const std::vector<std::string>& argv, std::string& output) {
    const int argc = static_cast<int>(argv.size());
    BoxOptions o = parse_args(argc, argv);
    output.clear();
    struct Reset {
        std::string* caller_out;
        ~Reset() { g_out = caller_out; }
    } reset{g_out};
    g_out = &output;
    // Header: the command line, as stock genbox writes it.
    std::string header = std::string("# ") + kProgram;
    for (int i = 1; i < argc; ++i)
        header += " " + rt::quote_word(argv[i]);
    out(header + "\n");

    // Stock: rounding is segmented when -n asks for more than 2 segments, when inverted
    // (cylinders and spheres cannot face inward; 32 segments unless -n says otherwise) and for
    // .OBJ. Edges get 2^levels segments (-n rounded up to a power of two, at least 2) and each
    // corner octant is subdivided `levels` times.
    int nsegs = o.nsegs;
    if ((o.obj || o.invert) && nsegs == 1) nsegs = 32;
    int levels = 1;
    for (int n = nsegs - 1; (n >>= 1) > 0;)
        ++levels;
    Box box(o);
    if (o.obj)
        write_obj(o, flat_faces(o, box, levels));
    else if (o.round && levels > 1)
        write_segmented(o, flat_faces(o, box, levels));
    else
        write_radiance(o, box);
}

} // namespace rt
