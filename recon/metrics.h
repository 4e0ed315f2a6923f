// metrics.h: image differences between a test picture and a reference: RMSE, relative RMSE,
// PSNR and SSIM on a stated tone mapping, FLIP / HDR-FLIP, and Yee's perceptual test (OIIO).
#pragma once
#include "recon/flip.h"
#include "recon/image_io.h"

#include <string>
#include <vector>

namespace rt::recon {

struct MetricOptions {
    double ppd = flip_default_ppd(); // FLIP viewing distance in pixels per degree
    double flip_threshold = 0.1;     // share of pixels with FLIP error above this
    double exposure = 0.0;           // stops applied to HDR pictures before PSNR/SSIM's mapping
    double rel_epsilon = 0.01;       // relative RMSE: (t - r)^2 / (r^2 + epsilon)
    double yee_luminance = 100.0;    // compare_Yee's adaptation luminance (cd/m^2), idiff's default
    double yee_fov = 45.0;           // and field of view (degrees)
    bool flip = true, yee = true;    // the costly ones can be skipped (reported as NaN / -1)
    int threads = 0;
};

struct Metrics {
    bool hdr = false;
    double rmse = 0, rel_rmse = 0, psnr = 0, ssim = 0;
    double flip_mean = 0, flip_share = 0;
    HdrFlipInfo flip_hdr; // exposures used when hdr
    long yee_failures = 0;
    double yee_share = 0;
};

// Channel values that are not finite (NaN, infinities): every metric of a picture holding one
// would be NaN. zero_nonfinite() sets them to 0 and returns how many there were.
size_t count_nonfinite(const Image& img);
size_t zero_nonfinite(Image& img);

// Root mean square difference over pixels and channels, on the values as given.
double rmse(const std::vector<float>& test, const std::vector<float>& ref);
// sqrt(mean((t - r)^2 / (r^2 + epsilon))) (Rousselle et al. 2011's relative MSE, rooted).
double rel_rmse(const std::vector<float>& test, const std::vector<float>& ref, double epsilon);
// 10 log10(peak^2 / MSE); +infinity for identical inputs.
double psnr(const std::vector<float>& test, const std::vector<float>& ref, double peak = 1.0);
// Mean SSIM (Wang, Bovik, Sheikh and Simoncelli 2004): 11x11 Gaussian window of sigma 1.5,
// K1 = 0.01, K2 = 0.03, dynamic range 1, over the windows that fit inside the picture (the
// whole picture as one window when it is smaller), averaged over the three channels.
double ssim(const std::vector<float>& test, const std::vector<float>& ref, int width, int height);
// The tone mapping PSNR and SSIM see: display values as stored for LDR pictures; for HDR ones
// the sRGB encoding of clamp(value * 2^exposure, 0, 1) (what a viewer shows at that exposure).
std::vector<float> display_values(const Image& img, double exposure);
// Pixels failing Yee's perceptual test through OIIO's ImageBufAlgo::compare_Yee, on the values
// as stored (as `idiff -p` does).
long yee_failures(const Image& test, const Image& ref, double luminance, double fov, int threads);

// Every metric. LDR pictures go to FLIP sRGB-decoded, HDR pictures to HDR-FLIP. Throws rt::Error
// (User) when sizes differ or one picture is HDR and the other not. flip_map, if given, receives
// the per-pixel FLIP error.
Metrics compare_images(const Image& test, const Image& ref, const MetricOptions& options,
                       std::vector<float>* flip_map = nullptr);

} // namespace rt::recon
