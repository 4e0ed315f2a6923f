// nconv.cpp: reconstructs a full picture from a sparse sample picture (normalized convolution).
#include "recon/nconv.h"
#include "recon/image_io.h"
#include "rtrace_core/args.h"
#include "rtrace_core/error.h"
#include "rtrace_core/output_file.h"
#include "rtrace_core/tool_main.h"
#include "rtrace_core/picture.h"

#include <chrono>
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
    std::string edges; // -e: an edge map for -M ea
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

[[noreturn]] void usage_error(const std::string& what) {
    throw rt::user_error(what + " (usage: nconv [-M nc|vnc|ea|pp][-G sigma][-C frac][-E dz dn da]"
                                "[-L][-F][-g gbuffer.exr][-e edges][-et t][-ew w][-n threads][-o out.ext [-ow]][-t][-defaults] "
                                "[sparse.hdr])");
}

Options parse(const std::vector<std::string>& a) {
    Options o;
    for (size_t i = 1; i < a.size(); ++i) {
        const std::string& s = a[i];
        size_t used = 1;
        if (s == "-M") {
            o.nc.method = rt::recon::parse_method(rt::arg_value(a, i));
        } else if (s == "-G") {
            o.nc.sigma = rt::real_arg(a, i);
            if (o.nc.sigma < 0) usage_error("-G must not be negative");
        } else if (s == "-C") {
            o.certainty = rt::real_arg(a, i);
            if (!(o.certainty > 0)) usage_error("-C must be positive");
        } else if (s == "-E") {
            o.nc.depth_tolerance = rt::real_arg(a, i, 1);
            o.nc.normal_tolerance = rt::real_arg(a, i, 2);
            o.nc.albedo_tolerance = rt::real_arg(a, i, 3);
            used = 3;
            if (!(o.nc.depth_tolerance > 0 && o.nc.normal_tolerance > 0 &&
                  o.nc.albedo_tolerance > 0))
                usage_error("-E tolerances must be positive");
        } else if (s == "-g" || s == "-e" || s == "-o") {
            (s == "-g" ? o.gbuffer : s == "-e" ? o.edges : o.output) = rt::arg_value(a, i);
        } else if (s == "-et") {
            o.nc.edge_threshold = rt::real_arg(a, i);
            if (!(o.nc.edge_threshold >= 0)) usage_error("-et must not be negative");
        } else if (s == "-ew") {
            o.nc.edge_weight = rt::real_arg(a, i);
            if (!(o.nc.edge_weight >= 0)) usage_error("-ew must not be negative");
        } else if (s == "-n") {
            o.nc.threads = rt::int_arg(a, i);
            if (o.nc.threads < 1) usage_error("-n needs a positive whole number");
        } else {
            used = 0;
            if (s == "-ow") {
                o.overwrite = true;
            } else if (s == "-L" || s == "-L-") {
                o.nc.log_domain = s == "-L";
            } else if (s == "-F" || s == "-F-") {
                o.nc.first_order = s == "-F";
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
        i += used;
    }
    if (o.certainty > 0) {
        if (o.nc.method == rt::recon::Method::VariableScale)
            o.nc.vs_samples = o.certainty;
        else
            o.nc.min_certainty = o.certainty;
    }
    // Options against each other, before any work.
    if (o.nc.method == rt::recon::Method::EdgeAware && o.gbuffer.empty() && o.edges.empty())
        usage_error("-M ea needs a G-buffer (-g file.exr), an edge map (-e file) or both");
    if (o.nc.method != rt::recon::Method::EdgeAware && !(o.gbuffer.empty() && o.edges.empty())) {
        std::fprintf(stderr, "%s: warning - -g and -e guide -M ea only: not read for -M %s\n", kTool,
                     rt::recon::method_name(o.nc.method));
        o.gbuffer.clear();
        o.edges.clear();
    }
    if (!o.output.empty() && !o.overwrite && rt::file_exists(o.output))
        throw rt::user_error(o.output + ": output exists (use -ow to replace it)");
    return o;
}

void print_defaults(const Options& o) {
    const auto& n = o.nc;
    std::printf(
        "-M %-12s# method: nc (normalized convolution), vnc (variable scale), ea (edge-aware,"
        " needs -g or -e), pp (OIIO push-pull)\n",
        rt::recon::method_name(n.method));
    std::printf("-G %-12g# Gaussian sigma in pixels (0: %g x mean sample spacing)\n", n.sigma,
                n.density_scale);
    std::printf("-C %-12g# least certainty before a coarser scale is used: in lone samples (nc, ea;"
                " %g) or covered share (vnc; %g)\n",
                n.method == rt::recon::Method::VariableScale ? n.vs_samples : n.min_certainty,
                n.min_certainty, n.vs_samples);
    std::printf("-E %g %g %-6g# edge-aware tolerances: relative depth, normal, albedo\n",
                n.depth_tolerance, n.normal_tolerance, n.albedo_tolerance);
    std::printf("-et %-11g# edge map (-e): an edge where it exceeds this\n", n.edge_threshold);
    std::printf("-ew %-11g# edge map: a step onto or off an edge costs this many widths\n",
                n.edge_weight);
    std::printf("%-15s# edge-aware: first-order correction where samples sit off-centre (-F- off)\n",
                n.first_order ? "-F" : "-F-");
    std::printf("%-15s# filter log(1 + value / median) instead of the values (-L- linear)\n",
                n.log_domain ? "-L" : "-L-");
    std::printf("-n %-12d# threads (0: every core)\n", n.threads);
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
