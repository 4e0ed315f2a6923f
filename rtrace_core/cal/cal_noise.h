// cal_noise.h: the noise functions of Radiance's pattern language (noise3 and its gradient,
// fnoise3, rand), giving stock Radiance's values.
#pragma once

namespace rt::cal {

// Ken Perlin's improved noise ("Improving Noise", SIGGRAPH 2002) over his published
// permutation, in [-1,1].
double perlin_noise(double x, double y, double z);
// noise3x/y/z: the gradient as Radiance takes it, a backward difference with step 0.0005
// along axis (0 x, 1 y, 2 z).
double perlin_noise_slope(double x, double y, double z, int axis);
// fnoise3: fractal noise by midpoint subdivision of a lattice cube of side 1 down to 1/2000,
// with Radiance's integer hash at each lattice point.
double fractal_noise(double x, double y, double z);
// fnoise3 by the plain build (no vector instructions, no memo of cells): the same values as
// fractal_noise, whatever the processor; what the tests hold the AVX2 and AVX-512 builds to.
double fractal_noise_portable(double x, double y, double z);
// The two as a compiled pattern calls them, fixed once when it is compiled (no choice of the
// processor's build, nor a wrapper, at each call): of x[0..2], the axis for the slope.
using NoiseAt = double (*)(const double* x, int axis);
NoiseAt fractal_noise_at(); // the build for this processor (AVX2 where it has it)
double perlin_noise_slope_at(const double* x, int axis);
// rand(x): Radiance's pseudo-random function of x, in [0,1).
double cal_rand(double x);

} // namespace rt::cal
