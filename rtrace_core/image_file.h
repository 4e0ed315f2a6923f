// image_file.h: images of any format: read as one value per pixel, written from floats. Radiance
// pictures and the PNM family are handled here; every other format goes through the qsr_oiio
// module (OpenImageIO), loaded on first use.
#pragma once
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rt {

// One value per pixel, row 0 at the top.
struct ImagePlane {
    int width = 0, height = 0;
    std::vector<float> v; // width * height
    size_t nonfinite = 0; // pixels with a NaN or infinite value in the file, read as 0
};

// Reads a picture: Radiance pictures (any orientation) and the PNM family (PGM, PPM: ASCII or
// binary, 8 or 16 bits; PFM) here; every other format OpenImageIO reads (PNG, TIFF, OpenEXR,
// JPEG, ...: 8-bit, 16-bit, half or float, one channel or several) through the qsr_oiio module.
// Integer formats are scaled to [0, 1]; each pixel's value is the largest of its colour channels
// (alpha and depth left out), so a grey, RGB or RGBA map reads the same. NaNs read as 0. Throws
// rt::Error naming the file and `what` it was to be ("path: cannot read guide").
ImagePlane read_image_plane(const std::string& path, const std::string& what = "image");

class PictureReader;
class SpillFile;

// A picture's plane read a band of rows at a time, so that a guide far larger than memory can
// drive a render: Radiance pictures in the usual orientation ("-Y h +X w") are read on scanline by
// scanline, binary PGM/PPM (P5, P6) and PFM by seeking to the rows asked for; any other picture is
// read whole (read_image_plane) and handed out from memory. The values are read_image_plane's,
// pixel for pixel, and a file it would refuse is refused with its error.
class ImageRows {
  public:
    ImageRows(const std::string& path, const std::string& what = "image");
    // A plane made elsewhere (a traced guide, a picture turned once), width floats a row in row
    // order in an unlinked temporary file, read in bands.
    ImageRows(std::unique_ptr<SpillFile> plane, int width, int height, size_t nonfinite = 0);
    ~ImageRows();
    ImageRows(const ImageRows&) = delete;
    ImageRows& operator=(const ImageRows&) = delete;
    int width() const { return width_; }
    int height() const { return height_; }
    // False where the picture is held whole in memory.
    bool banded() const { return kind_ != Kind::Memory; }
    // Whether the file is checked through (every row read) only by reading its rows: a Radiance
    // picture in the usual orientation, read on as asked (every other is checked as it is opened).
    bool checked_by_reading() const { return kind_ == Kind::Radiance; }
    // Rows [r0, r1) (0 <= r0 <= r1 <= height) into out, width floats a row. Any rows may be asked
    // for; a Radiance picture reads on from the last row read, or from its start again.
    void read(int r0, int r1, float* out);
    // Pixels read so far that were NaN or infinite in the file (read as 0), each row counted the
    // first time it is read: the whole file's count once every row has been read.
    size_t nonfinite() const { return nonfinite_; }

  private:
    enum class Kind { Memory, Radiance, Pnm, Spill };
    Kind kind_ = Kind::Memory;
    std::string path_, what_;
    int width_ = 0, height_ = 0;
    size_t nonfinite_ = 0;
    std::vector<bool> counted_; // rows whose non-finite pixels are counted
    ImagePlane plane_;          // Memory
    // Pnm: where the rows start, their layout.
    std::ifstream in_;
    std::streamoff data_ = 0;
    int channels_ = 1, bytes_ = 1;
    long maxval_ = 255;
    bool pfm_ = false, little_ = false;
    std::vector<unsigned char> raw_;
    std::vector<float> lut_; // PGM/PPM: the value of each integer
    // Radiance: the reader and the next row it gives.
    std::unique_ptr<PictureReader> pic_;
    int next_ = 0, last_ = -1; // the next row it gives; the row in rgb_
    std::vector<float> rgb_;
    std::unique_ptr<SpillFile> spill_; // Spill
    void open_radiance();
    void turn_radiance();
    void read_ascii(long w, long h, int channels, long maxval);
    void read_oiio();
    void read_row(int r, float* out);
};

enum class PixelType { Auto, UInt8, UInt16, Float };

// Throws unless an image with this file name can be written (checked before any work).
void check_image_name(const std::string& path);

// How write_image_file writes: the pixel type (Auto: float where the format has floats, else 8
// bits; PGM/PPM 16 bits with UInt16), the alpha channel (-1: none), and for formats written
// through OpenImageIO the channel names (empty: OIIO's defaults) and an ImageDescription.
// encode_srgb: the values are linear and the file stores display values where it stores integers
// (PGM/PPM, or UInt8/UInt16 given): those are sRGB-encoded first, and tagged sRGB (else Linear).
struct ImageWriteOptions {
    PixelType type = PixelType::Auto;
    int alpha = -1;
    bool encode_srgb = false;
    std::string description;
    std::vector<std::string> channel_names;
};

// Writes an image of `channels` floats per pixel (row 0 at the top) in the format the name's
// extension asks for: .hdr/.pic (Radiance), .pgm/.ppm and .pfm here, anything else through the
// qsr_oiio module. Never replaces an existing file: it is written under a temporary name and
// linked into place only when complete. `software` records the command that made it.
void write_image_file(const std::string& path, int width, int height, int channels,
                      const std::vector<float>& data, const std::string& software,
                      const ImageWriteOptions& options = {});

// Writes a plane of one value a pixel, read from `rows` a band at a time, as write_image_file
// writes it (the same bytes): Radiance pictures, PGM/PPM, PFM and the formats written through
// OpenImageIO (its scanline writes, rt::OiioWriter) as the bands come, so that memory holds a
// band whatever the height.
void write_image_rows(const std::string& path, ImageRows& rows, const std::string& software);

// sRGB's transfer function (IEC 61966-2-1), linear to display value.
inline float srgb_encode(float c) {
    if (!(c > 0.0f)) return 0.0f;
    if (c <= 0.0031308f) return 12.92f * c;
    return 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// What an image written through OpenImageIO records besides its pixels.
struct ImageMeta {
    std::vector<std::string> channel_names; // empty: OIIO's defaults
    std::vector<std::pair<std::string, std::string>> attributes; // "Software", "ImageDescription"...
    double pixel_aspect = 0;                                     // 0: not recorded
};

// Writes through the qsr_oiio module whatever the name says (for writers that have written their
// own formats already), via a temporary renamed into place. Throws rt::Error.
void write_oiio_image(const std::string& path, int width, int height, int channels,
                      const float* data, PixelType type, const ImageMeta& meta);

} // namespace rt
