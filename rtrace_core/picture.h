// picture.h: Radiance RGBE pictures (header, resolution string, RLE scanlines) and the sparse sample picture.
#pragma once
#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace rt {

// The information header of a Radiance picture.
struct PictureHeader {
    // Header text lines in file order, without the "#?RADIANCE" magic line, without FORMAT= and
    // without the blank line: command lines ("rpict -vf ...") and VAR= lines ("VIEW= ...").
    std::vector<std::string> lines;
    std::string format = "32-bit_rle_rgbe";
    // Value of the last "NAME=" line (text after '=' with leading blanks removed), if any.
    std::optional<std::string> get(const std::string& name) const;
    // Product of all EXPOSURE= values (1 if none): true radiance = stored / exposure().
    double exposure() const;
    // Every VIEW= line's options, concatenated in order (later options override earlier ones).
    std::string view() const;
    // Sparse sample pictures carry "SAMPLED_PIXELS= n"; see is_sparse().
    bool is_sparse() const { return get("SAMPLED_PIXELS").has_value(); }
};

// A picture in memory. Row 0 is the top of the picture (the first scanline of a "-Y N +X M" file).
struct Picture {
    int width = 0, height = 0;
    std::vector<float> rgb;       // 3 * width * height, row-major from the top
    std::vector<uint8_t> sampled; // sparse pictures only: 1 where a sample exists, else empty
    PictureHeader header;
    int rows_read = 0;            // rows actually present (less than height for a truncated file)

    float* px(int x, int row) { return &rgb[3 * (static_cast<size_t>(row) * width + x)]; }
    const float* px(int x, int row) const { return &rgb[3 * (static_cast<size_t>(row) * width + x)]; }
};

// RGBE encoding exactly as Radiance's setcolr/colr_color.
void rgb_to_rgbe(const float rgb[3], uint8_t out[4]);
void rgbe_to_rgb(const uint8_t in[4], float rgb[3]);
// Sparse pictures: a sample whose value would encode as all-zero RGBE is written (0,0,0,1), which
// stock readers decode as black (about 1e-41); only (0,0,0,0) means "no sample".
void rgb_to_rgbe_sample(const float rgb[3], uint8_t out[4]);

// Reads a whole picture. `name` is used in error messages ("name: truncated scanline 17").
// With allow_truncated, a short file returns the rows it has (rows_read) instead of an error.
// Any resolution string orientation is accepted and the result is stored top-down, left-right.
Picture read_picture(std::istream& in, const std::string& name, bool allow_truncated = false);
Picture read_picture_file(const std::string& path, bool allow_truncated = false);
// Opens a picture file for reading; a system error (exit 2) where it cannot be read (missing,
// unreadable, a folder).
void open_picture_file(std::ifstream& in, const std::string& path);

// Reads a picture a scanline at a time, in the memory of a few scanlines whatever its size (the
// recovery of an interrupted render): the header and size first, then rows from the top. Only
// the usual orientation ("-Y h +X w", as every qsr tool writes) is read. Throws rt::Error (User)
// for a file that is not such a picture or holds corrupt run-length data.
class PictureReader {
  public:
    PictureReader(std::istream& in, const std::string& name);
    // How the scanlines of a picture in any orientation run (any_order below): along X (y_major)
    // or Y, top row or right column first (major_dec), right to left or bottom up (minor_dec).
    struct Order {
        bool y_major = true, major_dec = true, minor_dec = false;
    };
    // Any orientation taken: its scanlines are `scans()` of `scan_length()` pixels, as stored.
    PictureReader(std::istream& in, const std::string& name, bool any_order);
    const PictureHeader& header() const { return header_; }
    int width() const { return width_; }
    int height() const { return height_; }
    const Order& order() const { return order_; }
    int scans() const { return order_.y_major ? height_ : width_; }
    int scan_length() const { return order_.y_major ? width_ : height_; }
    // The next row (scanline: 3 * scan_length() floats) into rgb (3 * width floats) and, if not null, sampled (width flags: 0 for "no
    // sample" in a sparse picture, else 1); false at the end or where the file stops (truncated).
    bool read_row(float* rgb, uint8_t* sampled = nullptr);
    // The next row as it is stored, 4 RGBE bytes a pixel (for a lossless copy); false as read_row.
    bool read_row_rgbe(uint8_t* rgbe);
    int rows_read() const { return rows_; }

  private:
    std::istream& in_;
    std::string name_;
    PictureHeader header_;
    int width_ = 0, height_ = 0, rows_ = 0;
    Order order_;
    bool sparse_ = false, eof_ = false;
    size_t max_scan_ = 0, pos_ = 0;
    std::vector<uint8_t> buf_, scan_;
};

// Streams a picture out scanline by scanline, top row first ("-Y h +X w"), new-style RLE.
class PictureWriter {
  public:
    PictureWriter(std::ostream& out, const PictureHeader& header, int width, int height);
    // rgb: 3*width floats. sampled: nullptr for a full picture, else width flags (sparse picture).
    // Non-finite values are written as 0 (so are negatives), and counted.
    void write_row(const float* rgb, const uint8_t* sampled = nullptr);
    // A row of 4 RGBE bytes a pixel, written as it is (a lossless copy of another picture's row).
    void write_row_rgbe(const uint8_t* rgbe);
    int rows_written() const { return rows_; }
    // Pixels written so far with a NaN or infinite channel, for the tool's warning.
    uint64_t nonfinite() const { return nonfinite_; }

  private:
    std::ostream& out_;
    int width_, height_, rows_ = 0;
    uint64_t nonfinite_ = 0;
    std::vector<uint8_t> scan_;
};

// Returns the pixels written with a NaN or infinite channel (as 0).
uint64_t write_picture(std::ostream& out, const Picture& pic);
// The warning a tool prints when a picture it wrote held such pixels: "N non-finite pixels ...".
std::string nonfinite_warning(uint64_t n);
// Sets the NaN and infinite channels of a picture to 0 and returns the pixels that had one (for
// a writer that does not count them itself, such as an OpenEXR one).
uint64_t zero_nonfinite(Picture& pic);
// Writes to path through a temporary file renamed into place when complete.
void write_picture_file(const std::string& path, const Picture& pic);

} // namespace rt
