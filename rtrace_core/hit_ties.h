// hit_ties.h: stock's choice between two hits at (nearly) the same distance, the rules of its
// surfaces' and instances' intersection tests (raytrace.c rayreject, o_instance.c, o_mesh.c).
#pragma once

namespace rt {

struct Material;

// Stock's FTINY: hits on surfaces this close along the ray count as coincident.
constexpr double kTieWindow = 1e-6;

// What stock looks at in a hit when it decides a tie.
struct TieHit {
    double t = 0;
    bool placed = false;      // an instance or mesh: its test keeps only a strictly nearer hit
    bool transparent = false; // its material is nominally transparent (stock's istransp)
    bool front = false;       // the ray meets the surface's front
    // Definition order of the modifier stock compares (the surface's; an instance's own modifier
    // where it has one; a void instance's inner surface, read after every object of the scene
    // that places it: above them all).
    long rank = 0;
};

// Whether y, tested after x by stock, replaces x. An instance or mesh replaces only a strictly
// nearer hit (our arithmetic differs from stock's in the last bits: hits within a relative 1e-12
// count as equal). A surface replaces a hit farther than kTieWindow, never one nearer than that;
// within it, stock prefers an opaque material to a transparent one, then the front to the back,
// then the later modifier definition, and keeps the first of two equal ones.
bool tie_second_wins(const TieHit& x, const TieHit& y);
// Whether the two distances are the same to our rounding.
bool tie_same_distance(double a, double b);
// Stock's istransp: the materials it treats as nominally transparent in ties.
bool tie_transparent(const Material* m);

} // namespace rt
