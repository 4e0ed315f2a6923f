// nconv.h: reconstruction of a full picture from a sparse sample picture (normalized convolution
// and its variants), and the G-buffer that guides the edge-aware variant.
#pragma once
#include "rtrace_core/picture.h"

#include <string>
#include <vector>

namespace rt::recon {

enum class Method {
    Plain,         // the paper's normalized convolution, one Gaussian width (section 3.3)
    VariableScale, // width from the local sample spacing, through a certainty pyramid
    EdgeAware,     // domain-transform normalized convolution guided by a G-buffer; where no sample
                   // is inside a pixel's edges, the variable-scale result
    PushPull,      // OpenImageIO's ImageBufAlgo::fillholes_pushpull, as a baseline
    DomainTransform, // normalized convolution with the domain transform's recursive filter
                     // (recon/domain_transform.h) guided by an edge map and/or a G-buffer; where
                     // no sample is inside a pixel's edges, the variable-scale result
    DomainTransformLinear, // the same weights fitting a plane to the samples (first-order
                           // normalized convolution) instead of the first_order correction
};
// "nc", "vnc", "ea", "pp", "dt", "dt1"; parse_method throws rt::Error (User) for anything else.
const char* method_name(Method m);
Method parse_method(const std::string& name);

// Snapshot's G-buffer (OpenEXR channels "Z", "N.X" "N.Y" "N.Z", "id", "albedo.R" "albedo.G"
// "albedo.B"; any subset, at least one). Row 0 is the top row, as in Picture.
struct GBuffer {
    int width = 0, height = 0;
    std::vector<float> depth;  // 1 per pixel, or empty
    std::vector<float> normal; // 3 per pixel, or empty
    std::vector<float> id;     // 1 per pixel, or empty (compared for equality only)
    std::vector<float> albedo; // 3 per pixel, or empty
    std::vector<float> edges;  // 1 per pixel (an edge map, e.g. snapshot -E), or empty
};
// Reads a G-buffer through OpenImageIO; throws rt::Error (User) naming the file when it cannot be
// read or has none of the channels.
GBuffer read_gbuffer(const std::string& path);
// Adds an edge map (any guide image rt::read_guide reads: Radiance, PGM/PFM natively, the rest
// through OpenImageIO) to `g`; an empty `g` takes the map's size. Throws rt::Error (User) naming
// the file when it cannot be read or its size differs from g's.
void add_edge_map(GBuffer& g, const std::string& path);

struct NconvOptions {
    Method method = Method::Plain;
    double sigma = 0.0; // Gaussian standard deviation in pixels; 0 = from the sample density
    double density_scale = 1.0; // automatic sigma = density_scale * mean sample spacing
    // Plain and edge-aware: below this certainty (in units of a lone sample's own weight) a pixel
    // falls back to the next coarser scale; 0.05 is a lone sample about 2.4 sigma away.
    double min_certainty = 0.05;
    // Variable scale: every pyramid level is blurred with vs_sigma (in its own pixels) and a
    // pixel takes the finest level whose blurred certainty reaches vs_samples. Certainties
    // saturate at 1 per pyramid pixel, so this is the covered share of the window: the width
    // follows the local sample spacing.
    double vs_samples = 0.1;
    double vs_sigma = 1.0;
    // Edge-aware: differences that count as one Gaussian width across a surface: relative
    // depth, normal (sum of absolute component differences) and albedo; a change of id is an
    // edge that nothing crosses.
    double depth_tolerance = 0.05, normal_tolerance = 0.3, albedo_tolerance = 0.1;
    // Edge map: a pixel is an edge where the map exceeds edge_threshold (qsrpict's -Et default);
    // a step onto or off an edge pixel costs edge_weight Gaussian widths, so the samples on an
    // edge (the quadtree traces every edge pixel) and those on either side of it stay apart.
    double edge_threshold = 0.1, edge_weight = 20.0;
    // Edge-aware and domain transform: horizontal-then-vertical iterations of the transform, with
    // decreasing widths (Gastal and Oliveira eq. 14).
    int dt_iterations = 3;
    // Edge-aware and domain transform: correct the estimate to first order where its samples sit
    // off-centre (beside edges and changes of sample density; see nconv.cpp,
    // first_order_correction).
    bool first_order = true;
    // Filter log(1 + value / s), s the samples' median luminance, instead of the values: a
    // bright light's samples then no longer bleed far into dim surroundings (convex
    // combinations in that domain still stay within the samples' range).
    bool log_domain = false;
    int threads = 0; // 0 = every core
};

struct NconvReport {
    double sigma = 0.0; // width used at full resolution (plain, edge-aware)
    int levels = 0;     // pyramid levels computed (1 = no fallback needed)
    size_t samples = 0;
};

// Mean distance between samples, sqrt(pixels / samples).
double mean_spacing(size_t pixels, size_t samples);

// Reconstructs a full picture. `sparse.sampled` must be non-empty and hold at least one sample;
// sampled pixels are returned exactly, every other pixel gets a finite, non-negative value within
// the range of the samples. The result's header is the input's without SAMPLED_PIXELS= (the
// caller adds its command);
// `gbuffer` (G-buffer channels, an edge map or both) is required for EdgeAware and the
// DomainTransform methods and must match
// the picture's size.
Picture reconstruct(const Picture& sparse, const NconvOptions& options,
                    const GBuffer* gbuffer = nullptr, NconvReport* report = nullptr);

} // namespace rt::recon
