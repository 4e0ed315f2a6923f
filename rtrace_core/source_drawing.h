// source_drawing.h: light sources too small for the sampling grid, painted into the picture after
// it is sampled, as rpict does ("SmallSourceDrawing"): a sun or a small lamp that no pixel's ray
// happens to hit still shows, as its share of each pixel it covers.
#pragma once
#include "rtrace_core/render.h"
#include "rtrace_core/view.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace rt {

// A convex polygon in image coordinates ([0,1]^2, (0,0) the bottom left).
using ImagePolygon = std::vector<std::array<double, 2>>;

// The polygon's part inside the box [x0,x1] x [y0,y1] (empty when they do not overlap).
ImagePolygon clip_to_box(const ImagePolygon& p, double x0, double x1, double y0, double y1);
// The convex hull of the points, counter-clockwise.
ImagePolygon convex_hull(ImagePolygon pts);
// Area of a convex polygon.
double polygon_area(const ImagePolygon& p);
// The square of the polygon's least width, with y distances scaled by sqrt(aspect2) (the image's
// height over width, squared) so both axes count in units of the picture's width.
double min_width2(const ImagePolygon& p, double aspect2);

class SourceDrawing {
  public:
    // The sources whose image is narrower than the sampling spacing where it lies (rpict: its
    // -ps; spacing_at(xa, ra, xb, rb) gives it over columns xa..xb-1 and rows ra..rb-1 from the
    // top): every real and virtual source but illum's, and distant ones under 0.05 in radius;
    // none with -dv off or for a parallel view (a distant source there covers all or nothing).
    SourceDrawing(const Renderer& ren, const View& view, int xres, int yres, uint64_t seed,
                  const std::function<int(int, int, int, int)>& spacing_at);
    bool empty() const { return polys_.empty(); }
    size_t size() const { return polys_.size(); }
    // Paints them into rows r0..r1 (counted from the top) and columns [x0, x1) of rgb (3 floats a
    // pixel, rows of x1 - x0 pixels): where a source covers a share w of a pixel and a shadow ray
    // through the covered part's centre reaches it, the pixel becomes w x the source's value plus
    // (1 - w) x the pixel's, or w x the pixel's when the pixel already shows the source.
    void draw(int r0, int r1, int x0, int x1, float* rgb) const;

  private:
    struct Entry {
        int src;
        ImagePolygon poly;
        double xmin, xmax, ymin, ymax;
    };
    const Renderer& ren_;
    const View& view_;
    int xres_, yres_;
    uint64_t seed_;
    std::vector<Entry> polys_;

    bool image_polygon(const LightSource& s, ImagePolygon& out) const;
};

} // namespace rt
