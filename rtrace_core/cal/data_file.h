// data_file.h: Radiance's N-dimensional data files (.dat, read by brightdata, colordata and the
// *data materials) and their interpolation.
#pragma once
#include "rtrace_core/cal/cal_files.h"

#include <string>
#include <vector>

namespace rt::cal {

// The format: the number of dimensions N (1..6); per dimension "begin end count" for evenly
// spaced points, or "0 0 count p1 .. pcount" for given (monotonic) points; then the values, the
// last dimension varying fastest. '#' starts a comment to the end of the line. Values are kept
// in single precision, as stock keeps them, so lookups agree with stock's.
class DataFile {
  public:
    static constexpr int kMaxDimensions = 6;
    // Throws rt::Error (user) "name:line: what" for a malformed file.
    static DataFile parse(const std::string& text, const std::string& name);
    // Finds the file on the search path; throws rt::Error (system) when it is not there.
    static DataFile load(const SearchPath& path, const std::string& name);
    // Evenly spaced points (a picture's pixels, as stock's getpict() makes them): per dimension
    // its first point, its extent (last minus first) and its count (at least 2); the values
    // with the last dimension fastest.
    struct Axis {
        double org, siz;
        int n;
    };
    static DataFile grid(const std::string& name, const std::vector<Axis>& axes,
                         std::vector<float> values);

    int dimensions() const { return static_cast<int>(dim_.size()); }
    // The value at pt (dimensions() coordinates): multilinear between the points, extrapolated
    // linearly for one division beyond the ends and then tapering harmonically to zero.
    double value(const double* pt) const;
    double value(const std::vector<double>& pt) const { return value(pt.data()); }
    const std::string& name() const { return name_; }

  private:
    struct Dim {
        float org = 0, siz = 0; // first point, last minus first
        int n = 0;              // number of points
        std::vector<float> p;   // the points when not evenly spaced
    };
    std::string name_;
    std::vector<Dim> dim_;
    std::vector<float> data_;
    double interp(int d, std::size_t offset, const double* pt, double coef) const;
};

} // namespace rt::cal
