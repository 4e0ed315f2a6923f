// view.h: Radiance views (-vt -vp -vd -vu -vh -vv -vo -va -vs -vl), view files, VIEW= lines and the
// ray for a pixel.
#pragma once
#include "rtrace_core/vec.h"

#include <string>
#include <vector>

namespace rt {

struct View {
    char type = 'v'; // v l c h a s
    Vec3 vp{0, 0, 0};
    Vec3 vdir{0, 1, 0}; // as given (length = focal distance)
    Vec3 vup{0, 0, 1};
    double horiz = 45, vert = 45;
    double vfore = 0, vaft = 0;
    double hoff = 0, voff = 0; // -vs, -vl

    // Set by setup(): unit direction and image-plane axes.
    Vec3 dir_unit, hvec, vvec; // hvec, vvec unit
    double hn = 0, vn = 0;     // image-plane half... full extents (Radiance's sqrt(hn2), sqrt(vn2))

    // Validates and computes the derived fields; returns an error text or "" (Radiance's setview).
    std::string setup();
    // Radiance's viewaspect(): height/width of the view.
    double aspect() const { return vn / hn; }
    // Ray through image point (x, y) in [0,1]^2, (0,0) = bottom left. Returns the maximum ray
    // length (0 = unlimited) or a negative value when the point lies outside the view (fisheyes).
    double ray(double x, double y, Vec3& org, Vec3& dir) const;
    // Maps a world point to image coordinates (x, y in [0,1] when visible) and depth along the
    // view; returns false when it cannot be projected (behind a perspective view).
    bool project(const Vec3& p, double& x, double& y, double& depth) const;
    // " -vtv -vp ... -vl 0" as rpict writes it in VIEW= lines.
    std::string str() const;
};

// Parses one view option at args[i] (e.g. "-vp" with three numbers after it). Returns the number of
// extra arguments consumed, or -1 if args[i] is not a view option. Throws rt::Error on bad values.
// "-vf file" reads a view file or a picture's VIEW= lines. Messages start "where: " (a view file's
// file:line) unless `where` is empty.
int parse_view_option(View& v, const std::vector<std::string>& args, size_t i,
                      const std::string& tool);
// Applies view options from a string (" -vtv -vp 1 2 3 ..."), as in VIEW= lines.
void parse_view_string(View& v, const std::string& s, const std::string& where);
// Reads a view file: rview/rpict command lines, "VIEW=" lines, or a Radiance picture's header.
void read_view_file(View& v, const std::string& path);

// Radiance's normaspect(): fits the resolution to the view aspect (ap = pixel aspect, 0 = keep).
void normaspect(double view_aspect, double& pixel_aspect, int& xres, int& yres);

} // namespace rt
