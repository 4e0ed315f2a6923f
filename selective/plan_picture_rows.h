// plan_picture_rows.h: a plan's pictures (-Eq, -Ep) written row by row, top down, as the plan is
// made (PlanStream), in the memory of the rows in flight: the same bytes as write_plan_pictures.
#pragma once
#include "rtrace_core/output_file.h"
#include "selective/plan.h"

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rt {
class PictureWriter;
class OiioWriter;
}

namespace qsr {

// One of the plan's pictures, one channel of 0 and 1, written as its rows are final, with
// write_image_file's bytes: the formats qsr writes itself (Radiance, PGM/PPM, PFM) and the others
// through OpenImageIO's scanline writes (rt::OiioWriter).
class PictureRowsFile {
  public:
    // Creates the file under a temporary name (output_file.h) and writes its header.
    PictureRowsFile(const std::string& path, int width, int height, const std::string& software);
    ~PictureRowsFile();
    // Writes the next row (top down), `width` flags.
    void write_row(const uint8_t* row);
    // After the last row: the file is put in place (never over an existing one).
    void commit();

  private:
    enum class Kind { Radiance, Pgm, Pfm, Oiio } kind_;
    std::string path_;
    int width_, height_, next_ = 0;
    rt::OutputFile file_;
    std::ofstream out_;
    std::streamoff data_ = 0; // PFM: where the rows start (stored bottom up)
    std::unique_ptr<rt::PictureWriter> picture_;
    std::unique_ptr<rt::OiioWriter> oiio_;
    std::vector<float> rgb_;
    std::vector<unsigned char> bytes_;
};

// The plan's pictures as PlanStream makes the plan (or, in the corners mode, as the frame traces
// it: CornersFill): leaves (quadtree), cells and traced pixels (adaptive, corners) or every pixel
// (full) drawn into the rows they touch, and the rows above a given one written out. Pictures of
// the whole plan (quadtree_picture, samples_picture) pixel for pixel.
class PlanPictureRows {
  public:
    PlanPictureRows(const SelectiveOptions& o, int width, int height, const std::string& software);
    // Quadtree: a leaf's top and left sides (the picture's border is drawn as rows go out).
    void leaf(const rt::Leaf& l);
    // A cell filled in from its corners (adaptive, corners): its outline, closed ranges.
    void cell(const rt::GridCell& c);
    // A traced pixel (a sample of the plan).
    void traced(int x, int row);
    // Rows above `row` are final: written and let go.
    void written_below(int row);
    // After the last row: both files put in place.
    void commit();

  private:
    Mode mode_;
    int width_, height_, next_ = 0;
    std::unique_ptr<PictureRowsFile> tree_, samples_;
    std::map<int, std::vector<uint8_t>> tree_rows_, sample_rows_;
    uint8_t* at(std::map<int, std::vector<uint8_t>>& rows, int row);
};

} // namespace qsr
