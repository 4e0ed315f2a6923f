// image_oiio.h: what qsr takes from OpenImageIO, all through the one qsr_oiio module
// (rtrace_core/oiio), loaded the first time a run needs it, so that no tool pays OpenImageIO's
// start-up (some 250 libraries) unless it reads or writes such a format or uses these algorithms.
#pragma once
#include "rtrace_core/image_file.h"

#include <string>
#include <vector>

struct QsrImageRows; // the qsr_oiio module's (oiio/oiio_module.h)
struct QsrImageOut;

namespace rt {

// An image as OpenImageIO reads it: every channel as floats.
struct OiioImage {
    int width = 0, height = 0, channels = 0;
    int alpha = -1, z = -1;    // channel indices, or -1
    bool is_float = false;     // the file stores floating-point values
    std::vector<float> data;   // width * height * channels, row 0 at the top
    std::vector<std::string> channel_names;
};

// Each throws rt::Error (System) "what: OpenImageIO module not found (why)" when the module
// cannot be loaded; `what` names the file or the operation.

// Reads any format OpenImageIO reads; false with OpenImageIO's reason in `why` if it cannot.
bool read_oiio_image(const std::string& path, OiioImage& out, std::string& why);
// An image OpenImageIO reads, a band of rows at a time (its channels as OiioImage's, no data).
class OiioRows {
  public:
    // False with OpenImageIO's reason in `why` if it cannot be read so (read it whole instead).
    bool open(const std::string& path, OiioImage& info, std::string& why);
    ~OiioRows();
    // The rows to read at a time (about 64; a tiled file's rows of tiles).
    int band() const { return band_; }
    // Rows [y0, y1) (y0 a multiple of band(), y1 too or the height), every channel, into out;
    // false with the reason in why.
    bool read(int y0, int y1, float* out, std::string& why);

  private:
    ::QsrImageRows* rows_ = nullptr;
    int band_ = 1;
};

// Whether OpenImageIO has a writer for this file name (else false, with why).
bool oiio_writable(const std::string& path, std::string& why);
// Writes `path` in the format its name asks for (Auto: float where the format has floats, else 8
// bits); false with OpenImageIO's reason in `why`. The caller handles temporaries.
bool write_oiio_file(const std::string& path, int width, int height, int channels,
                     const float* data, PixelType type, int alpha, const ImageMeta& meta,
                     std::string& why);

// A file written through OpenImageIO a band of rows at a time, top down: write_oiio_file's bytes
// once every row is in, in the memory of a band (the format's own buffering aside).
class OiioWriter {
  public:
    // Creates `path` as write_oiio_file would; false with OpenImageIO's reason in `why`. The
    // caller handles temporaries.
    bool open(const std::string& path, int width, int height, int channels, PixelType type, int alpha,
              const ImageMeta& meta, std::string& why);
    ~OiioWriter(); // a file not closed is left unfinished, for the caller to remove
    // Rows [y0, y1), y0 the first row not yet written, `channels` floats a pixel.
    bool write(int y0, int y1, const float* data, std::string& why);
    // After the last row: the file finished.
    bool close(std::string& why);

  private:
    ::QsrImageOut* out_ = nullptr;
};

// ImageBufAlgo::fillholes_pushpull: `rgba` (4 per pixel; alpha 1 at samples, 0 at holes) filled
// in; returns 3 floats per pixel. Throws rt::Error (Internal) if OpenImageIO fails.
std::vector<float> fill_holes_push_pull(int width, int height, const std::vector<float>& rgba,
                                        int threads);
// ImageBufAlgo::compare_Yee(reference, test) of two RGB images (3 floats per pixel): the number
// of pixels that fail.
long yee_failures(int width, int height, const float* reference, const float* test,
                  double luminance, double fov, int threads);

} // namespace rt
