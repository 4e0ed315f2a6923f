// nconv.cpp: reconstructs a full picture from a sparse sample picture (normalized convolution).
#include "recon/nconv.h"
#include "recon/image_io.h"
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/picture.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

const char* kTool = "nconv";

struct Options {
    rt::recon::NconvOptions nc;
    std::string input; // empty: standard input
    std::string gbuffer;
    std::string edges; // -e: an edge map for -M ea or dt
    std::string output; // empty: RGBE on standard output
    bool overwrite = false;
    bool defaults = false;
    bool report = false;
    double certainty = 0; // -C, given: min_certainty (nc, ea) or vs_samples (vnc)
};

// Radiance pictures keep their whole header through our own writer; OIIO writes the rest.
bool is_radiance_name(const std::string& path) {
    size_t dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    return ext == ".hdr" || ext == ".pic" || ext == ".rgbe";
}

// The numeric options and switches: one table parses them and prints their -defaults.
rt::OptionTable number_table(Options& o, rt::Color& tolerances) {
    auto& n = o.nc;
    return {
        {"-G", &n.sigma, "-G %-12g# filter sigma in pixels (0: from the mean sample spacing)\n", "",
         "", nullptr, 0, HUGE_VAL, nullptr, "sigma"},
        {"-C", &o.certainty,
         "-C %-12g# least certainty before a coarser scale is used: in lone samples (nc, ea, dt) or"
         " covered share (vnc)\n",
         "", "", nullptr, 0, HUGE_VAL, nullptr, "frac"},
        {"-E", &tolerances, "-E %g %g %-6g# edge-aware tolerances: relative depth, normal, albedo\n",
         "", "", nullptr, -HUGE_VAL, HUGE_VAL, nullptr, "dz dn da"},
        {"-et", &n.edge_threshold, "-et %-11g# edge map (-e): an edge where it exceeds this\n", "",
         "", nullptr, 0, HUGE_VAL, nullptr, "t"},
        {"-ew", &n.edge_weight,
         "-ew %-11g# edge map: a step onto or off an edge costs this many widths\n", "", "",
         nullptr, 0, HUGE_VAL, nullptr, "w"},
        {"-ei", &n.dt_iterations,
         "-ei %-11d# ea, dt, dt1: domain-transform iterations (row and column passes, narrowing)\n", "",
         "", nullptr, 1, 16, nullptr, "n"},
        {"-F", &n.first_order,
         "-F%c%-12s# ea, dt: first-order correction where samples sit off-centre\n"},
        {"-L", &n.log_domain, "-L%c%-12s# filter log(1 + value / median) instead of the values\n"},
        {"-n", &n.threads, "-n %-12d# threads (0: every core)\n", "", "", nullptr, 0, 4096,
         nullptr, "threads"},
    };
}

std::string usage() {
    Options o;
    rt::Color t;
    return "usage: nconv [-M nc|vnc|ea|pp|dt|dt1]" + rt::table_usage(number_table(o, t)) +
           "[-g gbuffer.exr][-e edges][-o out.ext [-ow]][-t][-defaults] [sparse.hdr]";
}

[[noreturn]] void usage_error(const std::string& what) {
    throw rt::user_error(what + " (" + usage() + ")");
}

Options parse(const std::vector<std::string>& a) {
    Options o;
    rt::Color tol(o.nc.depth_tolerance, o.nc.normal_tolerance, o.nc.albedo_tolerance);
    const rt::OptionTable table = number_table(o, tol);
    for (size_t i = 1; i < a.size(); ++i) {
        const std::string& s = a[i];
        const int used = rt::parse_table_option(table, a, i);
        if (used >= 0) {
            i += static_cast<size_t>(used);
        } else if (s == "-M") {
            o.nc.method = rt::recon::parse_method(rt::arg_value(a, i++));
        } else if (s == "-g" || s == "-e" || s == "-o") {
            (s == "-g" ? o.gbuffer : s == "-e" ? o.edges : o.output) = rt::arg_value(a, i++);
        } else if (s == "-ow") {
            o.overwrite = true;
        } else if (s == "-t") {
            o.report = true;
        } else if (s == "-defaults") {
            o.defaults = true;
        } else if (s.size() > 1 && s[0] == '-') {
            usage_error("unknown option \"" + s + "\"");
        } else if (o.input.empty()) {
            o.input = s;
        } else {
            usage_error("more than one input picture");
        }
    }
    if (!(tol.r > 0 && tol.g > 0 && tol.b > 0)) usage_error("-E tolerances must be positive");
    o.nc.depth_tolerance = tol.r;
    o.nc.normal_tolerance = tol.g;
    o.nc.albedo_tolerance = tol.b;
    if (o.certainty > 0) {
        if (o.nc.method == rt::recon::Method::VariableScale)
            o.nc.vs_samples = o.certainty;
        else
            o.nc.min_certainty = o.certainty;
    }
    // Options against each other, before any work.
    const bool guided_method = o.nc.method == rt::recon::Method::EdgeAware ||
                               o.nc.method == rt::recon::Method::DomainTransform ||
                               o.nc.method == rt::recon::Method::DomainTransformLinear;
    if (guided_method && o.gbuffer.empty() && o.edges.empty())
        usage_error(std::string("-M ") + rt::recon::method_name(o.nc.method) +
                    " needs a G-buffer (-g file.exr), an edge map (-e file) or both");
    if (!guided_method && !(o.gbuffer.empty() && o.edges.empty())) {
        std::fprintf(stderr,
                     "%s: warning - -g and -e guide -M ea, dt and dt1 only: not read for -M %s\n",
                     kTool, rt::recon::method_name(o.nc.method));
        o.gbuffer.clear();
        o.edges.clear();
    }
    if (!o.output.empty() && !o.overwrite && rt::file_exists(o.output))
        throw rt::user_error(o.output + ": output exists (use -ow to replace it)");
    return o;
}

// The values this run would use, from the same table that parsed them.
void print_defaults(Options o) {
    std::printf("-M %-12s# method: nc (normalized convolution), vnc (variable scale), ea (edge-aware,"
                " needs -g or -e), pp (OIIO push-pull), dt (domain-transform recursive filter, needs -g or -e), dt1 (dt with a linear fit)\n",
                rt::recon::method_name(o.nc.method));
    o.certainty =
        o.nc.method == rt::recon::Method::VariableScale ? o.nc.vs_samples : o.nc.min_certainty;
    rt::Color tol(o.nc.depth_tolerance, o.nc.normal_tolerance, o.nc.albedo_tolerance);
    std::fputs(rt::table_defaults(number_table(o, tol)).c_str(), stdout);
}

int run(const std::vector<std::string>& args) {
    Options o = parse(args);
    if (o.defaults) {
        print_defaults(o);
        return 0;
    }
    using Clock = std::chrono::steady_clock;
    auto since = [](Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    };
    const auto t0 = Clock::now();
    const std::string name = o.input.empty() ? "standard input" : o.input;
    rt::Picture in;
    if (o.input.empty()) {
        std::ios::sync_with_stdio(false);
        in = rt::read_picture(std::cin, name);
    } else {
        in = rt::read_picture_file(o.input);
    }
    if (!in.header.is_sparse())
        throw rt::user_error(name + ": not a sparse sample picture (no SAMPLED_PIXELS= line)");
    rt::recon::GBuffer gb;
    if (!o.gbuffer.empty()) gb = rt::recon::read_gbuffer(o.gbuffer);
    if (!o.edges.empty()) rt::recon::add_edge_map(gb, o.edges);
    const bool guided = !o.gbuffer.empty() || !o.edges.empty();
    if (guided && (gb.width != in.width || gb.height != in.height))
        throw rt::user_error((o.gbuffer.empty() ? o.edges : o.gbuffer) + ": guide size " +
                             std::to_string(gb.width) + "x" + std::to_string(gb.height) +
                             " does not match the picture's " + std::to_string(in.width) + "x" +
                             std::to_string(in.height));
    const double t_read = since(t0);
    const auto t1 = Clock::now();
    rt::recon::NconvReport rep;
    rt::Picture out;
    try {
        out = rt::recon::reconstruct(in, o.nc, guided ? &gb : nullptr, &rep);
    } catch (const rt::Error& e) {
        if (e.kind() == rt::ErrorKind::User) throw rt::user_error(name + ": " + e.what());
        throw;
    }
    const double t_recon = since(t1);
    const auto t2 = Clock::now();
    const std::string command = rt::join_args(args);
    out.header.lines.push_back(command);
    if (const uint64_t bad = rt::zero_nonfinite(out)) // never a NaN in a picture, whatever the format
        std::fprintf(stderr, "%s: warning - %s\n", kTool, rt::nonfinite_warning(bad).c_str());
    if (o.output.empty()) {
        std::ios::sync_with_stdio(false);
        rt::write_picture(std::cout, out);
    } else if (is_radiance_name(o.output)) {
        rt::write_picture_file(o.output, out);
    } else {
        std::string desc = "#?RADIANCE\n";
        for (const auto& l : out.header.lines)
            desc += l + "\n";
        rt::write_image_file(o.output, out.width, out.height, 3, out.rgb, command,
                             rt::recon::write_options(o.output, 3, true, desc));
    }
    if (o.report)
        std::fprintf(stderr,
                     "%s: %s, %zu samples of %dx%d, sigma %.3g, %d level(s); read %.3f s, "
                     "reconstruct %.3f s, write %.3f s\n",
                     kTool, rt::recon::method_name(o.nc.method), rep.samples, in.width, in.height,
                     rep.sigma, rep.levels, t_read, t_recon, since(t2));
    return 0;
}

} // namespace

int main(int argc, char** argv) { return rt::tool_main(kTool, run, argc, argv); }
