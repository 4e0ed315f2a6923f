// trace_guide.cpp: the traced guide (see trace_guide.h): a grid of primary rays and the cells
// whose corners disagree.
#include "selective/trace_guide.h"

#include "rtrace_core/geometry.h"
#include "rtrace_core/rng.h"
#include "rtrace_core/threads.h"

#include "rtrace_core/spill_file.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace qsr {
namespace {

// Mirrors and glass panes show what lies in (mirror) or behind (glass, passed straight through,
// as a thin pane does) them, up to this many deep.
constexpr int kThrough = 4;

// What a mirror or glass pane shows at the hit: the surface its ray meets next (seen_surf,
// seen_mat, seen_normal; -1 where it leaves the scene). Cast without shading, counted as rays.
void look_through(const rt::Renderer& ren, const rt::Hit& first, const rt::Material& first_mat,
                  GuideSample& s) {
    rt::Vec3 org = s.point, dir = s.dir, n = first.normal;
    int skip = first.surf;
    const rt::Material* m = &first_mat;
    for (int k = 0;
         k < kThrough && m && (m->type == rt::MatType::Mirror || m->type == rt::MatType::Glass);
         ++k) {
        if (m->type == rt::MatType::Mirror) dir = dir - n * (2 * rt::dot(dir, n));
        rt::Hit h;
        ren.stats().rays.add();
        if (!ren.bvh().intersect(org, dir, 0.0, skip, h)) {
            s.seen_surf = s.seen_mat = -1;
            return;
        }
        m = rt::hit_material(ren.scene(), h);
        s.seen_surf = h.surf;
        s.seen_mat = m ? m->index : -1;
        s.seen_normal = h.normal;
        org = org + dir * h.t, n = h.normal, skip = h.surf;
    }
}

// The sample of one grid point: the ray through the pixel's centre (no -pj jitter: the guide is
// a map of the scene, not a picture) with the pixel's own random stream.
GuideSample trace_point(const rt::Renderer& ren, const rt::View& view, int xres, int yres, int x,
                        int row, const TraceGuideOptions& o) {
    GuideSample s;
    s.t = rt::kHuge;
    const int y = yres - 1 - row; // the view counts rows from the bottom
    const uint64_t seed = rt::pixel_seed(x, y, o.seed);
    rt::Rng rng(seed);
    const double tmax = view.ray((x + 0.5) / xres, (y + 0.5) / yres, s.org, s.dir);
    if (tmax < -rt::kFtiny) return s; // outside a fisheye's circle: black, as the picture has it
    rt::Ray r = ren.primary(s.org, s.dir, tmax, &rng);
    ren.stats().primary_rays.add();
    ren.trace(r);
    for (int c = 0; c < 3; ++c) {
        const double v = r.col[c];
        s.rgb[c] = std::isfinite(v) && v > 0 ? static_cast<float>(v) : 0.0f;
    }
    if (r.t < rt::kHuge && r.hit.surf >= 0) {
        const rt::Material* m = rt::hit_material(ren.scene(), r.hit);
        s.surf = s.seen_surf = r.hit.surf;
        s.mat = s.seen_mat = m ? m->index : -1;
        s.traced = m && needs_tracing(*m, o.glossy_spec);
        s.t = r.t;
        s.point = s.org + s.dir * r.t;
        s.normal = s.seen_normal = r.hit.normal;
        if (m) look_through(ren, r.hit, *m, s);
    }
    return s;
}

// Whether a's and b's hits lie on one continuous surface: each off the other's tangent plane by
// at most depth_tol of the nearer distance, plus the bend their normals allow (a curved surface
// leaves its tangent plane by about chord x sin(turn)). Measured across the planes, a plane seen
// at a grazing angle is no step however far apart its corners' distances are.
bool continuous(const GuideSample& a, const GuideSample& b, double depth_tol) {
    const rt::Vec3 chord = b.point - a.point;
    const double bend =
        std::sqrt(rt::dot(chord, chord)) * rt::length(rt::cross(a.normal, b.normal));
    const double allowed = depth_tol * std::min(a.t, b.t) + bend;
    return std::min(std::fabs(rt::dot(chord, a.normal)), std::fabs(rt::dot(chord, b.normal))) <=
           allowed;
}

// Radiance's bright(): the luminance weights of its RGB primaries.
double luminance(const float* c) {
    return 0.265 * c[0] + 0.670 * c[1] + 0.065 * c[2];
}

} // namespace

std::vector<int> grid_lines(int length, int step) {
    std::vector<int> v;
    if (length <= 0) return v;
    step = std::max(step, 1);
    for (int x = 0; x < length - 1; x += step)
        v.push_back(x);
    v.push_back(length - 1);
    return v;
}

bool needs_tracing(const rt::Material& m, double glossy_spec) {
    switch (m.type) {
    case rt::MatType::Dielectric:
    case rt::MatType::Interface:
        return true;
    case rt::MatType::Plastic:
    case rt::MatType::Metal:
    case rt::MatType::Trans: {
        // A smooth specular surface mirrors the scene (its reflection is a picture of its own);
        // a rough one whose specular part is large shows highlights and -ss noise.
        const bool smooth = m.rough <= 0.02;
        const bool mirrors =
            smooth && (m.spec > 0.01 || (m.type == rt::MatType::Trans && m.tspec > 0.01));
        return mirrors || m.spec >= glossy_spec;
    }
    default:
        return false;
    }
}

GuideGrid trace_guide_grid(const rt::Renderer& ren, const rt::View& view, int xres, int yres,
                           const TraceGuideOptions& o) {
    GuideGrid g;
    g.width = xres, g.height = yres;
    g.xs = grid_lines(xres, o.step);
    g.ys = grid_lines(yres, o.step);
    const size_t nx = g.xs.size(), ny = g.ys.size();
    g.s.resize(nx * ny);
    const uint64_t rays0 = ren.stats().rays.load(), primary0 = ren.stats().primary_rays.load();
    std::atomic<size_t> next{0};
    rt::run_threads(std::max(1, o.threads), [&] {
        for (size_t j; (j = next.fetch_add(1)) < ny;)
            for (size_t i = 0; i < nx; ++i)
                g.s[j * nx + i] = trace_point(ren, view, xres, yres, g.xs[i], g.ys[j], o);
    });
    g.rays = ren.stats().rays.load() - rays0;
    g.primary = ren.stats().primary_rays.load() - primary0;
    return g;
}

bool one_surface(const GuideSample& a, const GuideSample& b, const TraceGuideOptions& o) {
    if (a.traced || b.traced) return false;
    if (a.surf != b.surf || a.mat != b.mat) return false; // another surface, or hit against miss
    if (a.seen_surf != b.seen_surf || a.seen_mat != b.seen_mat)
        return false;            // in a mirror, through glass
    if (a.surf < 0) return true; // both left the scene
    const double crease = std::cos(o.crease_deg * M_PI / 180);
    return rt::dot(a.normal, b.normal) >= crease &&
           rt::dot(a.seen_normal, b.seen_normal) >= crease && continuous(a, b, o.depth_tol);
}

namespace {

// How badly the straight line between grid points p and q (next to each other along a row or a
// column) stands for the light between them, relative to its level: the step p -> q against the
// steps just before p and just after q on the same surface. A ramp (a soft shadow's, the fall of
// light) steps evenly and is interpolated well; a sharp shadow edge, a highlight or a change of
// slope inside the cell steps unlike both its neighbours. Without a neighbour on the same surface
// the step itself counts, as rpict's -pt compares its corners.
double side_break(const GuideGrid& g, long i0, long j0, long i1, long j1, double c,
                  const TraceGuideOptions& o) {
    const long nx = static_cast<long>(g.xs.size()), ny = static_cast<long>(g.ys.size());
    const GuideSample &p = g.at(i0, j0), &q = g.at(i1, j1);
    auto inside = [&](long i, long j) { return i >= 0 && i < nx && j >= 0 && j < ny; };
    const long pi = 2 * i0 - i1, pj = 2 * j0 - j1, qi = 2 * i1 - i0, qj = 2 * j1 - j0;
    const GuideSample* before =
        inside(pi, pj) && one_surface(g.at(pi, pj), p, o) ? &g.at(pi, pj) : nullptr;
    const GuideSample* after =
        inside(qi, qj) && one_surface(q, g.at(qi, qj), o) ? &g.at(qi, qj) : nullptr;
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = q.rgb[k] - p.rgb[k];
        double dev = std::fabs(d);
        if (before && after)
            dev = std::min(std::fabs(d - (p.rgb[k] - before->rgb[k])),
                           std::fabs(d - (after->rgb[k] - q.rgb[k])));
        else if (before)
            dev = std::fabs(d - (p.rgb[k] - before->rgb[k]));
        else if (after)
            dev = std::fabs(d - (after->rgb[k] - q.rgb[k]));
        worst = std::max(worst, dev / (0.5 * (p.rgb[k] + q.rgb[k]) + c));
    }
    return worst;
}

// A cell's edge strength: 1 where its corners are not on one surface, else its sides' breaks.
float cell_strength(const GuideGrid& g, size_t i, size_t j, size_t i1, size_t j1, double c,
                    const TraceGuideOptions& o) {
    const GuideSample* k[4] = {&g.at(i, j), &g.at(i1, j), &g.at(i, j1), &g.at(i1, j1)};
    for (int p = 0; p < 4; ++p)
        for (int q = p + 1; q < 4; ++q)
            if (!one_surface(*k[p], *k[q], o)) return 1.0f;
    const long a = static_cast<long>(i), b = static_cast<long>(j), a1 = static_cast<long>(i1),
               b1 = static_cast<long>(j1);
    double e = 0;
    if (a1 > a)
        e = std::max({e, side_break(g, a, b, a1, b, c, o), side_break(g, a, b1, a1, b1, c, o)});
    if (b1 > b)
        e = std::max({e, side_break(g, a, b, a, b1, c, o), side_break(g, a1, b, a1, b1, c, o)});
    return e < o.min_step ? 0.0f : static_cast<float>(std::min(e, 1.0));
}

// The last picture row of cell row j's pixels: the next cell row's first but one, or the last.
int cell_row_end(const GuideGrid& g, size_t j) {
    const size_t ny = g.ys.size(), j1 = std::min(j + 1, ny - 1);
    return j1 + 1 == ny ? g.ys[j1] : g.ys[j1] - 1;
}

} // namespace

namespace {

// c: a tenth of the mean luminance (sum over count grid points), as snapshot's ln(L + c): steps
// count relative to the light where the picture is bright, and the fall of light toward black is
// no edge.
double dark_lift(double sum, size_t count) { return std::max(0.1 * sum / static_cast<double>(count), 1e-30); }

// The cells of grid row j (a single grid line, in a picture one pixel wide or high, makes cells
// of that line alone) into band: the picture's rows from g.ys[j] to the next cell row's, width
// floats a row, zero where nothing is marked. g holds grid rows j - 1 .. j + 2 at least.
void cell_row(const GuideGrid& g, size_t j, double c, const TraceGuideOptions& o, float* band) {
    const size_t nx = g.xs.size(), ny = g.ys.size();
    const size_t j1 = std::min(j + 1, ny - 1);
    for (size_t i = 0; i + 1 < std::max<size_t>(nx, 2); ++i) {
        const size_t i1 = std::min(i + 1, nx - 1);
        const float e = cell_strength(g, i, j, i1, j1, c, o);
        if (e <= 0) continue;
        // The cell's pixels up to its right and lower corners, which are the next cells'
        // (but for the last column and row): a mark reaches no cell beside it, which a
        // plan that splits every cell holding an edge, its corners included, would split.
        const int x1 = i1 + 1 == nx ? g.xs[i1] : g.xs[i1] - 1, r1 = cell_row_end(g, j);
        for (int r = g.ys[j]; r <= r1; ++r) {
            float* row = &band[static_cast<size_t>(r - g.ys[j]) * g.width];
            for (int x = g.xs[i]; x <= x1; ++x)
                row[x] = std::max(row[x], e);
        }
    }
}

} // namespace

rt::Guide guide_from_grid(const GuideGrid& g, const TraceGuideOptions& o) {
    rt::Guide out;
    out.width = g.width, out.height = g.height;
    out.v.assign(static_cast<size_t>(g.width) * g.height, 0.0f);
    if (g.s.empty()) return out;
    double sum = 0;
    for (const GuideSample& s : g.s)
        sum += luminance(s.rgb);
    const double c = dark_lift(sum, g.s.size());
    for (size_t j = 0; j + 1 < std::max<size_t>(g.ys.size(), 2); ++j)
        cell_row(g, j, c, o, &out.v[static_cast<size_t>(g.ys[j]) * g.width]);
    return out;
}

rt::Guide trace_guide(rt::Renderer& ren, const rt::View& view, int xres, int yres,
                      const TraceGuideOptions& o, GuideGrid* grid_out) {
    // The ambient calculation set aside (-av alone, as at -ab 0) and made anew afterwards: the
    // guide's rays make no records and read none, so the render's cache is the one it would be.
    const bool swap = ren.options().ab > 0;
    if (swap) ren.set_ambient(std::make_unique<rt::Ambient>(ren));
    GuideGrid g = trace_guide_grid(ren, view, xres, yres, o);
    if (swap) {
        ren.set_ambient(nullptr); // the cache's file closed before it is opened again
        ren.set_ambient(rt::make_ambient(ren));
    }
    rt::Guide guide = guide_from_grid(g, o);
    if (grid_out) *grid_out = std::move(g);
    return guide;
}

} // namespace qsr

namespace qsr {
namespace {

// What guide_from_grid reads of a grid point, as it is kept on file (the ray itself is not).
struct PackedSample {
    double point[3], normal[3], seen_normal[3], t;
    int32_t surf, mat, seen_surf, seen_mat;
    float rgb[3];
    uint8_t traced;
};

PackedSample pack(const GuideSample& s) {
    PackedSample p{};
    for (int k = 0; k < 3; ++k) {
        p.point[k] = s.point[k], p.normal[k] = s.normal[k], p.seen_normal[k] = s.seen_normal[k];
        p.rgb[k] = s.rgb[k];
    }
    p.t = s.t;
    p.surf = s.surf, p.mat = s.mat, p.seen_surf = s.seen_surf, p.seen_mat = s.seen_mat;
    p.traced = s.traced;
    return p;
}

GuideSample unpack(const PackedSample& p) {
    GuideSample s;
    for (int k = 0; k < 3; ++k) {
        s.point[k] = p.point[k], s.normal[k] = p.normal[k], s.seen_normal[k] = p.seen_normal[k];
        s.rgb[k] = p.rgb[k];
    }
    s.t = p.t;
    s.surf = p.surf, s.mat = p.mat, s.seen_surf = p.seen_surf, s.seen_mat = p.seen_mat;
    s.traced = p.traced != 0;
    return s;
}

} // namespace

TracedGuide trace_guide_rows(rt::Renderer& ren, const rt::View& view, int xres, int yres,
                             const TraceGuideOptions& o) {
    const bool swap = ren.options().ab > 0; // as trace_guide
    if (swap) ren.set_ambient(std::make_unique<rt::Ambient>(ren));
    GuideGrid g; // the grid's lines, and a window of its rows
    g.width = xres, g.height = yres;
    g.xs = grid_lines(xres, o.step);
    g.ys = grid_lines(yres, o.step);
    const size_t nx = g.xs.size(), ny = g.ys.size();
    const uint64_t rays0 = ren.stats().rays.load(), primary0 = ren.stats().primary_rays.load();
    // The grid, a band of grid rows at a time on the threads, kept in row order; the luminance
    // summed in guide_from_grid's order.
    rt::SpillFile grid("traced guide's grid");
    double sum = 0;
    const int threads = std::max(1, o.threads);
    const size_t band = std::max<size_t>(16, 4 * static_cast<size_t>(threads));
    std::vector<GuideSample> traced;
    std::vector<PackedSample> packed;
    for (size_t j0 = 0; j0 < ny; j0 += band) {
        const size_t j1 = std::min(ny, j0 + band);
        traced.assign((j1 - j0) * nx, GuideSample());
        std::atomic<size_t> next{j0};
        rt::run_threads(threads, [&] {
            for (size_t j; (j = next.fetch_add(1)) < j1;)
                for (size_t i = 0; i < nx; ++i)
                    traced[(j - j0) * nx + i] = trace_point(ren, view, xres, yres, g.xs[i], g.ys[j], o);
        });
        packed.resize(traced.size());
        for (size_t k = 0; k < traced.size(); ++k) {
            sum += luminance(traced[k].rgb);
            packed[k] = pack(traced[k]);
        }
        grid.append(packed.data(), packed.size() * sizeof(PackedSample));
    }
    std::vector<GuideSample>().swap(traced);
    TracedGuide out;
    out.rays = ren.stats().rays.load() - rays0;
    out.primary = ren.stats().primary_rays.load() - primary0;
    if (swap) {
        ren.set_ambient(nullptr); // the cache's file closed before it is opened again
        ren.set_ambient(rt::make_ambient(ren));
    }
    // The guide's rows, cell row by cell row, each from the grid rows around it.
    auto plane = std::make_unique<rt::SpillFile>("traced guide");
    std::vector<float> rows;
    const size_t nrow = nx * sizeof(PackedSample);
    for (size_t j = 0; nx > 0 && j + 1 < std::max<size_t>(ny, 2); ++j) {
        const size_t lo = j > 0 ? j - 1 : 0, hi = std::min(ny, j + 3);
        packed.resize((hi - lo) * nx);
        grid.read(lo * nrow, packed.data(), packed.size() * sizeof(PackedSample));
        g.row0 = lo;
        g.s.resize(packed.size());
        for (size_t k = 0; k < packed.size(); ++k) g.s[k] = unpack(packed[k]);
        rows.assign(static_cast<size_t>(cell_row_end(g, j) - g.ys[j] + 1) * xres, 0.0f);
        cell_row(g, j, dark_lift(sum, nx * ny), o, rows.data());
        plane->append(rows.data(), rows.size() * sizeof(float));
    }
    if (nx == 0 || ny == 0) { // an empty picture: nothing to mark
        rows.assign(static_cast<size_t>(xres) * std::max(0, yres), 0.0f);
        plane->append(rows.data(), rows.size() * sizeof(float));
    }
    out.rows = std::make_unique<rt::ImageRows>(std::move(plane), xres, yres);
    return out;
}

} // namespace qsr
