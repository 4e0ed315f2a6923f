// dat_fuzz.cpp: libFuzzer target for the .dat reader and its interpolation.
#include "rtrace_core/cal/data_file.h"
#include "rtrace_core/error.h"

#include <cmath>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        rt::cal::DataFile d = rt::cal::DataFile::parse(
            std::string(reinterpret_cast<const char*>(data), size), "fuzz.dat");
        const double probes[] = {-1e6, -1.5, 0, 0.37, 1, 2.5, 1e6};
        for (double a : probes) {
            double pt[rt::cal::DataFile::kMaxDimensions];
            for (int i = 0; i < d.dimensions(); ++i)
                pt[i] = a * (i + 1) * 0.7;
            double v = d.value(pt);
            (void)v;
        }
    } catch (const rt::Error&) {
    }
    return 0;
}
