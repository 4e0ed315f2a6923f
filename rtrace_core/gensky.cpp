// gensky.cpp: Radiance sky descriptions, as stock gensky(1): CIE clear (+s -s), intermediate (+i -i),
// overcast (-c) and uniform (-u) skies over lib/skybright.cal, the sun from a date and time at a
// site (-a -o -m, time zones, solar time, -y for the almanac's solar position) or from -ang.
// rt::gensky() (scene_tools.h); the gensky tool and the scene reader call it.
#include "rtrace_core/scene_tools.h"

#include "rtrace_core/args.h"
#include "rtrace_core/error.h"

#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

namespace {

const double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;
const char* const kUsage = "usage: gensky month day hour [options] | gensky -ang altitude azimuth "
                           "[options] | gensky -defaults";
// Luminous efficacies (lm/W) that turn luminances into Radiance's watts: daylight (D65) for the
// sky, illuminant B for the sun's beam, as Radiance's color.h.
const double kSkyEfficacy = 203.0;
const double kSunEfficacy = 208.0;

enum SkyType { kClear = 1, kOvercast = 2, kUniform = 3, kIntermediate = 4 };

// Time zones and their standard meridians (degrees west), as stock gensky knows them; the first
// of a repeated name wins.
struct Zone {
    const char* name;
    double meridian;
};
const Zone kZones[] = {
    {"YST", 135},   {"YDT", 120},   {"PST", 120},  {"PDT", 105},  {"MST", 105},  {"MDT", 90},
    {"CST", 90},    {"CDT", 75},    {"EST", 75},   {"EDT", 60},   {"AST", 60},   {"ADT", 45},
    {"NST", 52.5},  {"NDT", 37.5},  {"GMT", 0},    {"BST", -15},  {"CET", -15},  {"CEST", -30},
    {"EET", -30},   {"EEST", -45},  {"AST", -45},  {"ADT", -60},  {"GST", -60},  {"GDT", -75},
    {"IST", -82.5}, {"IDT", -97.5}, {"JST", -135}, {"NDT", -150}, {"NZST", -180}, {"NZDT", -195},
};

struct Sky {
    int type = kClear;
    bool sun = true;
    int year = 0; // -y: the almanac (Michalsky) solar position; 0: the simple one
    int month = 0, day = 0; // month 0: -ang gave the sun's position
    double hour = 0;
    bool solar_time = false;           // "+hour": local solar time, not standard time
    double altitude = 0, azimuth = 0;  // radians; azimuth west of south
    double latitude = 0.66;            // radians north
    double longitude = 2.13;           // radians west
    double meridian = 120 * kDeg;      // standard meridian, radians west
    double zenith = 0;                 // -b/-B value
    int zenith_unit = 0;               // 1 -b radiance, -1 -B irradiance, 0 computed
    double solar = 0;                  // -r/-R value
    int solar_unit = 0;                // 1 -r radiance, -1 -R irradiance, 0 computed
    double turbidity = 2.45;
    double ground_reflectance = 0.2;
};

std::string format(const char* fmt, ...) {
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof(buf), fmt, ap);
    va_end(ap);
    return buf;
}

bool overcast(const Sky& s) { return s.type == kOvercast || s.type == kUniform; }

rt::Error use_error(const std::string& what) { return rt::user_error(what + "; " + kUsage); }

// "hour[:min]" or "hour.frac", "+" in front for solar time, a time zone after it (not with "+").
// Returns true where a zone set the standard meridian.
bool parse_hour(const std::string& word, Sky& s) {
    size_t i = 0;
    s.solar_time = !word.empty() && word[0] == '+';
    if (s.solar_time) ++i;
    size_t start = i;
    while (i < word.size() && (std::isdigit(static_cast<unsigned char>(word[i])) || word[i] == '.'))
        ++i;
    std::string whole = word.substr(start, i - start);
    if (i < word.size() && word[i] == ':') {
        size_t m0 = ++i;
        while (i < word.size() && std::isdigit(static_cast<unsigned char>(word[i]))) ++i;
        auto h = rt::parse_int(whole, 0, 24);
        auto m = rt::parse_int(word.substr(m0, i - m0), 0, 59);
        if (!h || !m) throw rt::user_error("bad time \"" + word + "\"");
        s.hour = *h + *m / 60.0;
    } else {
        auto h = rt::parse_real(whole);
        if (!h) throw rt::user_error("bad time \"" + word + "\"");
        s.hour = *h;
    }
    if (i == word.size()) return false;
    std::string zone = word.substr(i);
    if (s.solar_time || !std::isalpha(static_cast<unsigned char>(zone[0])))
        throw rt::user_error("bad time format \"" + word + "\"");
    for (char& c : zone) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    for (const Zone& z : kZones)
        if (zone == z.name) {
            s.meridian = z.meridian * kDeg;
            return true;
        }
    std::string known;
    for (const Zone& z : kZones) known += std::string(known.empty() ? "" : " ") + z.name;
    throw rt::user_error("unknown time zone \"" + word.substr(i) + "\" (known: " + known + ")");
}

void parse_options(const rt::Args& a, bool zone_meridian, Sky& s) {
    for (size_t i = 4; i < a.size(); ++i) {
        const std::string& w = a[i];
        if (w.size() != 2 || (w[0] != '-' && w[0] != '+')) throw use_error("bad option \"" + w + "\"");
        bool plus = w[0] == '+';
        switch (w[1]) {
        case 's': s.type = kClear; s.sun = plus; break;
        case 'i': s.type = kIntermediate; s.sun = plus; break;
        case 'c': s.type = kOvercast; break;
        case 'u': s.type = kUniform; break;
        case 'y': s.year = rt::int_arg(a, i++, 1, 1, 9999); break;
        case 'r':
        case 'R':
            s.solar_unit = w[1] == 'R' ? -1 : 1;
            s.solar = rt::real_arg(a, i++);
            break;
        case 'b':
        case 'B':
            s.zenith_unit = w[1] == 'B' ? -1 : 1;
            s.zenith = rt::real_arg(a, i++);
            break;
        case 't': s.turbidity = rt::real_arg(a, i++); break;
        case 'g': s.ground_reflectance = rt::real_arg(a, i++); break;
        case 'a': s.latitude = rt::real_arg(a, i++) * kDeg; break;
        case 'o': s.longitude = rt::real_arg(a, i++) * kDeg; break;
        case 'm': {
            double m = rt::real_arg(a, i++) * kDeg;
            if (!zone_meridian) s.meridian = m; // a time zone on the hour wins
            break;
        }
        default: throw use_error("unknown option \"" + w + "\"");
        }
    }
}

// Days into the year (no leap days), as the simple solar position counts them.
int julian_day(int month, int day) {
    static const int kStart[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
    return kStart[month - 1] + day;
}

double wrap(double r, double period) {
    while (r < 0) r += period;
    while (r >= period) r -= period;
    return r;
}

// The almanac's solar position (Michalsky 1988, valid 1950-2050): declination, and with `st`
// the local solar time, from days since noon UT on 1 January 2000.
double almanac_declination(const Sky& s, double mjd, double* st) {
    double L = wrap(280.460 * kDeg + 0.9856474 * kDeg * mjd, 2 * kPi);
    double g = wrap(357.528 * kDeg + 0.9856003 * kDeg * mjd, 2 * kPi);
    double l = L + 1.915 * kDeg * std::sin(g) + 0.020 * kDeg * std::sin(2 * g);
    double ep = 23.439 * kDeg - 4e-7 * kDeg * mjd;
    if (st) {
        double ra = std::atan2(std::sin(l) * std::cos(ep), std::cos(l));
        double utime = 24 * (mjd - std::floor(mjd)) + 12;
        double lmst = 6.697375 + 0.0657098242 * mjd + utime - s.longitude * (12 / kPi);
        *st = wrap(lmst - ra * (12 / kPi) + 12, 24);
    }
    return std::asin(std::sin(ep) * std::sin(l));
}

// The sun's altitude and azimuth from the date and time; appends the two comment lines.
void sun_from_date(Sky& s, std::string& out) {
    double sd, st = s.hour;
    int jd = julian_day(s.month, s.day);
    if (s.year) {
        int d = jd + ((s.month > 2) && !(s.year & 3)) + (s.year - 1949) * 365 + (s.year - 1949) / 4;
        double mjd = d + (s.hour + s.meridian * (12 / kPi)) / 24 + (2432916.5 - 2451545.);
        sd = almanac_declination(s, mjd, s.solar_time ? nullptr : &st);
    } else {
        sd = 0.4093 * std::sin((2 * kPi / 365) * (jd - 81));
        if (!s.solar_time)
            st += 0.170 * std::sin((4 * kPi / 373) * (jd - 80)) -
                  0.129 * std::sin((2 * kPi / 355) * (jd - 8)) +
                  (12 / kPi) * (s.meridian - s.longitude);
    }
    double h = st * (kPi / 12);
    s.altitude = std::asin(std::sin(s.latitude) * std::sin(sd) -
                           std::cos(s.latitude) * std::cos(sd) * std::cos(h));
    s.azimuth = -std::atan2(std::cos(sd) * std::sin(h),
                            -std::cos(s.latitude) * std::sin(sd) -
                                std::sin(s.latitude) * std::cos(sd) * std::cos(h));
    out += format("# Local solar time: %.2f\n", st);
    out += format("# Solar altitude and azimuth: %.1f %.1f\n", s.altitude / kDeg, s.azimuth / kDeg);
}

// E0*F2/L0 for the clear (or intermediate) sky: a polynomial in the sun's altitude.
double sky_normalisation(const Sky& s) {
    static const double kClearFit[5] = {2.766521, 0.547665, -0.369832, 0.009237, 0.059229};
    static const double kInterFit[5] = {3.5556, -2.7152, -1.3081, 1.0660, 0.60227};
    const double* c = s.type == kIntermediate ? kInterFit : kClearFit;
    double x = (s.altitude - kPi / 4) / (kPi / 4), v = c[4];
    for (int i = 3; i >= 0; --i) v = v * x + c[i];
    return v;
}

void write_sky(Sky& s, std::string& out) {
    if (s.month) sun_from_date(s, out);
    if (!overcast(s) && s.altitude > 87 * kDeg) {
        std::fprintf(stderr, "gensky: warning - sun too close to zenith, reducing altitude to 87 "
                             "degrees\n");
        out += "# warning - sun too close to zenith, reducing altitude to 87 degrees\n";
        s.altitude = 87 * kDeg;
    }
    double dir[3] = {-std::sin(s.azimuth) * std::cos(s.altitude),
                     -std::cos(s.azimuth) * std::cos(s.altitude), std::sin(s.altitude)};
    double norm = 1, f2 = 0;
    if (s.type == kOvercast) norm = 0.777778;
    if (s.type == kClear) {
        f2 = 0.274 * (0.91 + 10 * std::exp(-3 * (kPi / 2 - s.altitude)) + 0.45 * dir[2] * dir[2]);
        norm = sky_normalisation(s) / f2 / kPi;
    } else if (s.type == kIntermediate) {
        f2 = (2.739 + .9891 * std::sin(.3119 + 2.6 * s.altitude)) *
             std::exp(-(kPi / 2 - s.altitude) * (.4441 + 1.48 * s.altitude));
        norm = sky_normalisation(s) / f2 / kPi;
    }
    double zenith = s.zenith;
    if (s.zenith_unit == -1) {
        zenith /= norm * kPi;
    } else if (s.zenith_unit == 0) {
        zenith = overcast(s) ? 8.6 * dir[2] + .123
                             : (1.376 * s.turbidity - 1.81) * std::tan(s.altitude) + 0.38;
        if (s.type == kIntermediate) zenith = (zenith + 8.6 * dir[2] + .123) / 2;
        zenith = zenith < 0 ? 0 : zenith * 1000 / kSkyEfficacy;
    }
    double ground = zenith * norm, solar = s.solar;
    out += format("# Ground ambient level: %.1f\n", ground);
    bool sun = s.sun;
    if (!overcast(s) && dir[2] > 0 && (!s.solar_unit || solar > 0)) {
        if (s.solar_unit == -1) {
            solar /= 5.98e-5 * dir[2];
        } else if (s.solar_unit == 0) {
            solar = 1.5e9 / kSunEfficacy * (1.147 - .147 / (dir[2] > .16 ? dir[2] : .16));
            if (s.type == kIntermediate) solar *= 0.15; // stock's fudge factor
        }
        ground += 6e-5 / kPi * solar * dir[2];
    } else {
        sun = false;
    }
    ground *= s.ground_reflectance;
    if (sun) {
        out += format("\nvoid light solar\n0\n0\n3 %.3e %.3e %.3e\n", solar, solar, solar);
        out += format("\nsolar source sun\n0\n0\n4 %f %f %f 0.5\n", dir[0], dir[1], dir[2]);
    }
    out += "\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n";
    if (overcast(s))
        out += format("3 %d %.3e %.3e\n", s.type, zenith, ground);
    else
        out += format("7 %d %.3e %.3e %.3e %f %f %f\n", s.type, zenith, ground, f2, dir[0],
                      dir[1], dir[2]);
}

void write_defaults(const Sky& s, std::string& out) {
    out += "+s\t\t\t\t# Sunny sky with sun\n";
    out += format("-g %f\t\t\t# Ground plane reflectance\n", s.ground_reflectance);
    out += format("-t %f\t\t\t# Atmospheric turbidity\n", s.turbidity);
    out += format("-a %f\t\t\t# Site latitude (degrees)\n", s.latitude / kDeg);
    out += format("-o %f\t\t\t# Site longitude (degrees)\n", s.longitude / kDeg);
    out += format("-m %f\t\t\t# Standard meridian (degrees)\n", s.meridian / kDeg);
}

} // namespace

namespace rt {

void gensky(const std::vector<std::string>& argv, std::string& out) {
    out.clear();
    Sky s;
    if (argv.size() == 2 && argv[1] == "-defaults") return write_defaults(s, out);
    if (argv.size() < 4) throw use_error("arg count");
    bool zone_meridian = false;
    if (argv[1] == "-ang") {
        auto alt = parse_real(argv[2]), azi = parse_real(argv[3]);
        if (!alt || !azi) throw use_error("bad angle after -ang");
        s.altitude = *alt * kDeg;
        s.azimuth = *azi * kDeg;
    } else {
        auto month = parse_int(argv[1], 1, 12);
        if (!month) throw use_error("bad month \"" + argv[1] + "\"");
        auto day = parse_int(argv[2], 1, 31);
        if (!day) throw use_error("bad day \"" + argv[2] + "\"");
        s.month = static_cast<int>(*month);
        s.day = static_cast<int>(*day);
        zone_meridian = parse_hour(argv[3], s);
    }
    parse_options(argv, zone_meridian, s);
    if (s.year && (s.year < 1950 || s.year > 2050))
        std::fprintf(stderr, "gensky: warning - year should be in range 1950-2050\n");
    if (s.month && !s.solar_time && std::fabs(s.meridian - s.longitude) > 45 * kDeg)
        std::fprintf(stderr, "gensky: warning - %.1f hours between standard meridian and longitude\n",
                     (s.longitude - s.meridian) * 12 / kPi);
    out = "# " + join_args(argv) + "\n";
    write_sky(s, out);
}

} // namespace rt
