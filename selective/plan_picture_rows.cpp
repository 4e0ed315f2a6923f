// plan_picture_rows.cpp: the plan's pictures written row by row (see plan_picture_rows.h).
#include "selective/plan_picture_rows.h"

#include "rtrace_core/error.h"
#include "rtrace_core/image_file.h"
#include "rtrace_core/image_oiio.h"
#include "rtrace_core/picture.h"

#include <algorithm>
#include <cctype>

namespace qsr {

namespace {

// The extension write_image_file goes by, in lower case.
std::string extension(const std::string& path) {
    const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string e = path.substr(dot + 1);
    for (char& c : e)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

} // namespace

PictureRowsFile::PictureRowsFile(const std::string& path, int width, int height,
                                 const std::string& software)
    : path_(path), width_(width), height_(height), file_(path) {
    if (rt::file_exists(path))
        throw rt::Error(rt::ErrorKind::User, path + ": exists (never overwritten)");
    const std::string e = extension(path);
    kind_ = e == "pfm"                                   ? Kind::Pfm
            : (e == "pgm" || e == "ppm" || e == "pnm")   ? Kind::Pgm
            : (e == "hdr" || e == "pic" || e == "rgbe") ? Kind::Radiance
                                                         : Kind::Oiio;
    if (kind_ == Kind::Oiio) { // write_image_file's spec: one channel, its own type, the command
        rt::check_image_name(path); // a name OpenImageIO has no writer for: the user's error
        rt::ImageMeta meta;
        if (!software.empty()) meta.attributes.push_back({"Software", software});
        oiio_ = std::make_unique<rt::OiioWriter>();
        std::string why;
        if (!oiio_->open(file_.temp_path(), width, height, 1, rt::PixelType::Auto, -1, meta, why))
            throw rt::Error(rt::ErrorKind::System, path + ": cannot write image (" + why + ")");
        rgb_.assign(static_cast<size_t>(width), 0.0f);
        return;
    }
    out_.open(file_.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out_) throw rt::system_error(path + ": cannot write image");
    // The headers write_image_file writes for one channel.
    if (kind_ == Kind::Radiance) {
        rt::PictureHeader h;
        if (!software.empty()) h.lines.push_back(software);
        picture_ = std::make_unique<rt::PictureWriter>(out_, h, width, height);
        rgb_.assign(3 * static_cast<size_t>(width), 0.0f);
    } else if (kind_ == Kind::Pfm) {
        out_ << "Pf\n" << width << " " << height << "\n-1\n";
        data_ = out_.tellp();
        rgb_.assign(static_cast<size_t>(width), 0.0f);
    } else {
        out_ << "P5\n";
        if (!software.empty()) out_ << "# " << software << "\n";
        out_ << width << " " << height << "\n255\n";
        bytes_.assign(static_cast<size_t>(width), 0);
    }
}

PictureRowsFile::~PictureRowsFile() = default;

void PictureRowsFile::write_row(const uint8_t* row) {
    if (next_ >= height_)
        throw rt::Error(rt::ErrorKind::Internal, path_ + ": more rows than the picture's");
    const size_t W = static_cast<size_t>(width_);
    if (kind_ == Kind::Oiio) {
        for (size_t x = 0; x < W; ++x)
            rgb_[x] = row[x] ? 1.0f : 0.0f;
        std::string why;
        if (!oiio_->write(next_, next_ + 1, rgb_.data(), why))
            throw rt::Error(rt::ErrorKind::System, path_ + ": cannot write image (" + why + ")");
        ++next_;
        return;
    }
    if (kind_ == Kind::Radiance) {
        for (size_t x = 0; x < W; ++x)
            rgb_[3 * x] = rgb_[3 * x + 1] = rgb_[3 * x + 2] = row[x] ? 1.0f : 0.0f;
        picture_->write_row(rgb_.data());
    } else if (kind_ == Kind::Pfm) {
        // PFM stores its rows bottom up: each row goes to its place.
        for (size_t x = 0; x < W; ++x)
            rgb_[x] = row[x] ? 1.0f : 0.0f;
        out_.seekp(data_ + static_cast<std::streamoff>(height_ - 1 - next_) *
                               static_cast<std::streamoff>(4 * W));
        out_.write(reinterpret_cast<const char*>(rgb_.data()), static_cast<std::streamsize>(4 * W));
    } else {
        for (size_t x = 0; x < W; ++x)
            bytes_[x] = row[x] ? 255 : 0;
        out_.write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(W));
    }
    if (!out_) throw rt::system_error(path_ + ": cannot write image");
    ++next_;
}

void PictureRowsFile::commit() {
    if (next_ != height_) throw rt::Error(rt::ErrorKind::Internal, path_ + ": rows missing");
    if (oiio_) {
        std::string why;
        if (!oiio_->close(why)) throw rt::Error(rt::ErrorKind::System, path_ + ": cannot write image (" + why + ")");
        file_.commit(false);
        return;
    }
    out_.flush();
    out_.close();
    if (!out_) throw rt::system_error(path_ + ": cannot write image");
    file_.commit(false); // a file that appeared meanwhile is still never replaced
}

// ---------------------------------------------------------------------------------------------

PlanPictureRows::PlanPictureRows(const SelectiveOptions& o, int width, int height,
                                 const std::string& software)
    : mode_(o.mode), width_(width), height_(height) {
    if (!o.quadtree_image.empty())
        tree_ = std::make_unique<PictureRowsFile>(o.quadtree_image, width, height, software);
    if (!o.samples_image.empty())
        samples_ = std::make_unique<PictureRowsFile>(o.samples_image, width, height, software);
}

uint8_t* PlanPictureRows::at(std::map<int, std::vector<uint8_t>>& rows, int row) {
    if (row < next_)
        throw rt::Error(rt::ErrorKind::Internal, "a plan picture's row drawn after it was written");
    std::vector<uint8_t>& v = rows[row];
    if (v.empty()) v.assign(static_cast<size_t>(width_), 0);
    return v.data();
}

void PlanPictureRows::leaf(const rt::Leaf& l) {
    if (!tree_) return;
    uint8_t* top = at(tree_rows_, l.row);
    std::fill(top + l.x, top + l.x + l.w, 1);
    for (int r = l.row; r < l.row + l.h; ++r)
        at(tree_rows_, r)[l.x] = 1;
}

void PlanPictureRows::cell(const rt::GridCell& c) {
    if (!tree_) return;
    auto set = [&](int x, int r) {
        if (x >= 0 && x < width_ && r >= 0 && r < height_) at(tree_rows_, r)[x] = 1;
    };
    for (int x = c.xa; x <= c.xb; ++x)
        set(x, c.ra), set(x, c.rb);
    for (int r = c.ra; r <= c.rb; ++r)
        set(c.xa, r), set(c.xb, r);
}

void PlanPictureRows::traced(int x, int row) {
    if (samples_) at(sample_rows_, row)[x] = 1;
    if (tree_ && (mode_ == Mode::Adaptive || mode_ == Mode::Corners))
        at(tree_rows_, row)[x] = 1; // as the blocks'
}

void PlanPictureRows::written_below(int row) {
    const size_t W = static_cast<size_t>(width_);
    const std::vector<uint8_t> ones(W, 1);
    for (row = std::min(row, height_); next_ < row; ++next_) {
        if (tree_) {
            std::vector<uint8_t> t =
                tree_rows_.count(next_) ? std::move(tree_rows_[next_]) : std::vector<uint8_t>(W, 0);
            if (mode_ == Mode::Full) {
                t = ones;
            } else if (mode_ == Mode::Quadtree) { // the picture's border closes the leaves' grid
                if (next_ == 0 || next_ == height_ - 1) t = ones;
                t[0] = t[W - 1] = 1;
            }
            tree_->write_row(t.data());
            tree_rows_.erase(next_);
        }
        if (samples_) {
            auto it = sample_rows_.find(next_);
            if (mode_ == Mode::Full)
                samples_->write_row(ones.data());
            else
                samples_->write_row(it != sample_rows_.end() ? it->second.data()
                                                             : std::vector<uint8_t>(W, 0).data());
            if (it != sample_rows_.end()) sample_rows_.erase(it);
        }
    }
}

void PlanPictureRows::commit() {
    written_below(height_);
    if (tree_) tree_->commit();
    if (samples_) samples_->commit();
}

} // namespace qsr
