// domain_transform.h: the domain transform's recursive filter (Gastal and Oliveira 2011, "Domain
// transform for edge-aware image and video processing", section 4.2) on normalized-convolution
// planes, and the transformed distances a guide (edge map, G-buffer) gives between neighbours.
#pragma once
#include "recon/filter.h"
#include "recon/nconv.h"

#include <vector>

namespace rt::recon {

// Transformed distances between neighbours (Gastal and Oliveira eq. 11, one range tolerance per
// feature): dx[i] between pixel i and its left neighbour, dy[i] to the pixel above, each
// 1 + sigma * s, s the sum of the guide's differences over their tolerances (relative depth,
// normal, albedo; NconvOptions) plus edge_weight where the step goes onto or off an edge pixel
// of the edge map (value above edge_threshold). A change of id, or geometry against background,
// is a distance of 1e12: nothing crosses it. Row 0 and column 0 get 1.
void guide_distances(const GBuffer& g, const NconvOptions& o, double sigma, std::vector<double>& dx,
                     std::vector<double>& dy);

// Edge-aware smoothing of every channel of `p` with the recursive filter in the transformed
// domain: `iterations` alternating horizontal and vertical passes, the standard deviation of pass
// i following the paper's eq. 14 (sigma * sqrt(3) * 2^(N-i) / sqrt(4^N - 1), so that the passes
// together have variance sigma^2 along each axis). A pass is the filter's exponential kernel
// a^t, t the transformed distance and a such that a^|j| has variance sigma_i^2 on the pixel grid
// (the paper's exp(-sqrt(2) / sigma_i) is the continuous limit), computed as two one-sided
// recursions (left to right, then right to left without the centre), scaled by (1 - a) / (1 + a)
// so that it sums to 1 on an edge-free line. Unlike the paper's normalized recursion (weight
// 1 - a^d at each pixel), it does not extend the last pixel before an edge or border past it:
// for normalized convolution, which divides by the filtered certainty anyway, that would give
// the samples beside an edge about sigma times the weight of the others. Only non-negative
// terms are added, so non-negative planes stay non-negative; the result is the same whatever
// the thread count.
void recursive_filter(Plane4& p, const std::vector<double>& dx, const std::vector<double>& dy,
                      double sigma, int iterations, int threads);

// The weight a lone sample keeps at its own pixel after recursive_filter on an edge-free plane
// far from the borders (the unit of the certainty threshold, as cascade_peak is for nc).
double recursive_filter_peak(double sigma, int iterations);

} // namespace rt::recon
