// edstat: reduces run files to tables. Before any work every input is checked (a readable regular
// file, none given twice) and every output path too (never an input, a device, a link or a
// directory); each output is locked while it is made and appears whole or not at all.
// Exit statuses: 0 ok, 1 internal error, 2 bad input, 4 write failed, 5 output busy.
#include <algorithm>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "correlation_tables.hpp"
#include "fit.hpp"
#include "fit_table.hpp"
#include "fit_window.hpp"
#include "h5file.hpp"
#include "input_files.hpp"
#include "order_table.hpp"
#include "output_file.hpp"
#include "parameters_table.hpp"
#include "summary_table.hpp"
#include "track_analysis.hpp"
#include "channel_balance.hpp"
#include "table_reader.hpp"
#include "tools_version.hpp"

namespace {

struct Options {
    std::string command;  // the command line, for the tables' first note
    std::vector<std::string> inputs;
    std::string output;
    std::string gr_output;
    bool gr_given = false;
    bool no_wall_clock = false;
    bool parameters = false;
    std::string fit_input, fit_column, fit_model = "power", fit_x = "t";
    bool fit_abs = false;
    analysis::FitWindowOptions window;
    analysis::PoolOptions pool;
    analysis::TrackOptions track = [] {
        analysis::TrackOptions t;
        t.box = -1.0;  // not given: the tables' own period, if they have one
        return t;
    }();
    double track_noise = 0.0;
    std::int64_t track_noise_seed = 1;
    std::string jackknife = "blocks";
    int balance_blocks = 10;
    bool balance_wall_clock = false;
};

void add_run_commands(CLI::App& app, Options& o) {
    const std::vector<std::pair<std::string, std::string>> commands = {
        {"vacf", "velocity autocorrelation psi_ij(t) with errors; run files of one state point are pooled"},
        {"msd", "affine-free mean squared displacement with errors and slopes; runs of one state point are pooled"},
        {"summary", "one row per run: T, pressure tensor, Z, collision rate, D, Q6, overlaps, speed"},
        {"q6", "planar q6 in the vorticity and shear planes with the noise floor, global Q6, crystal fraction"},
        {"balance", "one row per channel run: the rough wall's shear force against the weight, dissipation against "
                    "gravity's power, over blocks of production"}};
    for (const auto& [name, help] : commands) {
        CLI::App* sub = app.add_subcommand(name, help);
        sub->add_option("runs", o.inputs, "run files")->required();
        sub->add_option("-o,--output", o.output, "the table to write ('-': standard output)")->required();
    }
    for (const char* name : {"vacf", "msd", "q6"})
        app.get_subcommand(name)->add_flag("--fluid-only", o.pool.fluid_only,
                                           "only what each run saw before it crystallised: production blocks (snapshots "
                                           "for q6) ending before its crystallised_at");
    for (const char* name : {"vacf", "msd"})
        app.get_subcommand(name)
            ->add_option("--jackknife", o.jackknife,
                         "blocks: leave out one production block at a time (default); runs: one run at a time "
                         "(errors across independent replicas)")
            ->check(CLI::IsMember({"blocks", "runs"}));
    app.get_subcommand("q6")->add_option("--gr", o.gr_output, "also write the slabs' 2D g(r) to this table ('-': standard output)");
    app.get_subcommand("summary")->add_flag("--no-wall-clock", o.no_wall_clock,
                                            "leave out collisions_per_s and wall_s, so identical runs give identical bytes");
    app.get_subcommand("summary")->add_flag("--parameters", o.parameters,
                                            "the parameters table instead: each run's config, box edge and the "
                                            "hard-sphere values of its state point (Carnahan-Starling, Enskog, sound speed)");
}

void add_track_command(CLI::App& app, Options& o) {
    CLI::App* track = app.add_subcommand("track", "the experiment's analysis of tracked-particle tables (CSV or HDF5, "
                                                  "frame,particle,t,x,y,z[,vx,vy,vz]): per-layer psi and MSD, profiles");
    track->add_option("tables", o.inputs, "track tables (analysis/README.md, \"Track tables\")")->required();
    track->add_option("-o,--output", o.output, "the folder to write (it must not exist)")->required();
    track->add_option("--wall", o.track.wall, "y of the rough wall's plane (d)");
    track->add_option("--direction", o.track.direction, "+1: the flow lies at y > wall; -1: at y < wall")
        ->check(CLI::IsMember({-1, 1}));
    track->add_option("--layers", o.track.layers, "layers from the wall (default 5)")->check(CLI::Range(1, 1000));
    track->add_option("--layer-width", o.track.layer_width, "d (default 1)")->check(CLI::PositiveNumber);
    track->add_option("--travel", o.track.travel, "the mean-flow travel that sets a layer's velocity interval (default 0.1 d)")
        ->check(CLI::PositiveNumber);
    track->add_option("--max-lag", o.track.max_lag, "the longest lag of psi and the MSD, in frames (default 200)")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 30));
    track->add_option("--blocks", o.track.blocks, "blocks of frames for the jackknife (default 10)")->check(CLI::Range(2, 1000));
    track->add_option("--box", o.track.box, "x and z periodic of this length (d): adds each layer's planar q6 in the "
                                            "vorticity and shear planes (default: an edsim channel's own length, else "
                                            "0: none)")
        ->check(CLI::NonNegativeNumber);
    track->add_flag("--open-window", o.track.open_window,
                    "without a box: the centres are a camera's open window (not unwrapped periodic ones), and q6 "
                    "comes from the bonds of centres 2 d inside it");
    track->add_option("--velocity-frames", o.track.velocity_frames,
                      "every layer's displacement interval in frames, instead of the travel rule (a flow without mean "
                      "motion; default 0: the rule)")->check(CLI::Range(0, 1 << 30));
    track->add_option("--noise", o.track_noise, "add a tracking camera's Gaussian centroid noise of this standard "
                                                "deviation (d) to every coordinate (default 0: none)")
        ->check(CLI::Range(0.0, 0.5));
    track->add_option("--noise-seed", o.track_noise_seed, "the seed of --noise (default 1)");
    track->add_option("--q6-every", o.track.q6_every, "with --box: q6 from every k-th frame (default 10)")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 30));
}

void run_track(const Options& o) {
    std::vector<analysis::TrackTable> tables;
    for (const std::string& path : o.inputs) tables.push_back(analysis::read_track_table(path));
    if (o.track_noise > 0.0)
        for (auto& table : tables) analysis::add_centroid_noise(table, o.track_noise, o.track_noise_seed);
    analysis::TrackOptions options = o.track;
    // An edsim channel knows its period: its planar q6 needs no --box (other tables keep 0, none).
    if (options.box < 0.0) {
        options.box = tables.front().periodic_length;
        for (const auto& table : tables)
            if (table.periodic_length != options.box) options.box = 0.0;
    }
    const analysis::TrackTables t = analysis::track_tables(tables, options, o.command);
    std::vector<std::pair<std::string, analysis::Table>> named = {
        {"profile.tsv", t.profile}, {"density.tsv", t.density}, {"layers.tsv", t.layers}};
    for (std::size_t k = 0; k < t.psi.size(); ++k) {
        named.emplace_back("psi-layer-" + std::to_string(k) + ".tsv", t.psi[k]);
        named.emplace_back("msd-layer-" + std::to_string(k) + ".tsv", t.msd[k]);
    }
    analysis::write_table_folder(o.output, named);
}

void run_balance(const Options& o) {
    analysis::write_table(o.output, analysis::channel_balance_table(o.inputs, o.balance_blocks, o.balance_wall_clock, o.command));
}

void add_fit_command(CLI::App& app, Options& o) {
    CLI::App* fit = app.add_subcommand("fit", "weighted least-squares fit of one table column (power, exp, stretched)");
    fit->add_option("table", o.fit_input, "an edstat table")->required();
    fit->add_option("--column", o.fit_column, "the column to fit (its errors are COLUMN_err)")->required();
    fit->add_option("--model", o.fit_model, "power: A t^-alpha | exp: A exp(-t/tau) | stretched: A exp(-(t/tau)^beta)")
        ->check(CLI::IsMember({"power", "exp", "stretched"}));
    fit->add_option("--window", o.window.range, "t1:t2, the range of the x column to fit");
    fit->add_option("--x", o.fit_x, "the x column (default t)");
    fit->add_flag("--auto", o.window.automatic, "fit where the column stands above three standard errors");
    fit->add_option("--below", o.window.below, "with --auto: start the window where the column first falls below this value (the tail)");
    fit->add_flag("--abs", o.fit_abs, "fit the magnitude |C| (a tail that changes sign, e.g. a caged psi)");
    fit->add_option("-o,--output", o.output, "the fit table to write ('-': standard output)")->required();
}

// The outputs of the command, the table first.
std::vector<std::string> outputs_of(const Options& o) {
    std::vector<std::string> outputs = {o.output};
    if (o.gr_given) outputs.push_back(o.gr_output);
    return outputs;
}

// Every output path is checked against every input before any work is done ("-" is standard output).
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
    for (std::size_t k = 0; k < outputs.size(); ++k) {
        if (outputs[k] != "-") common::check_output_path(outputs[k], inputs);
        for (std::size_t j = 0; j < k; ++j)
            if (outputs[j] == outputs[k])
                throw common::BadPath(outputs[k] + ": given as two outputs (-o and --gr); name two files");
    }
}

// One lock per output file, held until every table is written.
std::vector<std::unique_ptr<common::OutputLock>> lock_outputs(const std::vector<std::string>& outputs) {
    std::vector<std::unique_ptr<common::OutputLock>> locks;
    for (const std::string& path : outputs)
        if (path != "-") locks.push_back(std::make_unique<common::OutputLock>(path));
    return locks;
}

void run_fit(const Options& o) {
    const analysis::ReadTable input = analysis::read_table(o.fit_input);
    const auto x = input.column(o.fit_x), sigma = input.column(o.fit_column + "_err");
    auto y = input.column(o.fit_column);
    if (o.fit_abs)
        for (double& value : y) value = std::fabs(value);
    const auto [t1, t2] = analysis::fit_window(o.window, x, y, sigma, o.fit_input, o.fit_column);
    const analysis::FitResult f = analysis::fit_model(o.fit_model, x, y, sigma, t1, t2);
    analysis::FitErrors errors;
    // The column's jackknife replicates (edstat vacf writes psi_jk1, psi_jk2, ...), refitted alike.
    std::vector<std::vector<double>> replicates;
    auto has = [&](const std::string& name) {
        return std::find(input.columns.begin(), input.columns.end(), name) != input.columns.end();
    };
    for (int b = 1; has(o.fit_column + "_jk" + std::to_string(b)); ++b) {
        replicates.push_back(input.column(o.fit_column + "_jk" + std::to_string(b)));
        if (o.fit_abs)
            for (double& value : replicates.back()) value = std::fabs(value);
    }
    if (replicates.size() >= 2) errors.data = analysis::jackknife_errors(f, x, replicates, sigma);
    errors.systematic = analysis::window_systematic(f, x, y, sigma);
    if (o.fit_model == "power" && has(o.fit_column + "_exponent") && has(o.fit_column + "_exponent_err"))
        errors.range = analysis::flat_range(x, input.column(o.fit_column + "_exponent"),
                                            input.column(o.fit_column + "_exponent_err"), f.values[1],
                                            errors.data.degrees_of_freedom, f.t_min, f.t_max);
    const std::string column = o.fit_abs ? "|" + o.fit_column + "|" : o.fit_column;
    analysis::write_table(o.output, analysis::fit_table(f, errors, o.command, o.fit_input, column));
}

void run_q6(const Options& o) {
    analysis::Table gr;
    const analysis::Table table = analysis::q6_table(o.inputs, o.command, o.gr_given ? &gr : nullptr, o.pool.fluid_only);
    analysis::write_table(o.output, table);
    if (o.gr_given) analysis::write_table(o.gr_output, gr);
}

void run_reduction(const Options& o, bool vacf, bool msd) {
    if (o.parameters) {
        std::vector<analysis::RunParameters> runs;
        for (const auto& path : o.inputs) runs.push_back(analysis::read_parameters(path));
        analysis::write_table(o.output, analysis::parameters_table(runs, o.command));
        return;
    }
    std::vector<analysis::RunData> runs;
    for (const auto& path : o.inputs) runs.push_back(analysis::read_run(path, vacf, msd));
    analysis::PoolOptions pool = o.pool;
    pool.jackknife_runs = o.jackknife == "runs";
    const analysis::Table table = vacf  ? analysis::vacf_table(runs, o.command, pool)
                                  : msd ? analysis::msd_table(runs, o.command, pool)
                                        : analysis::summary_table(runs, o.command, !o.no_wall_clock);
    analysis::write_table(o.output, table);
}

int fail(int status, const char* message) {
    std::fprintf(stderr, "edstat: error: %s\n", message);
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    common::ignore_file_size_signal();
    CLI::App app{"edstat: tables of psi(t), MSD and run summaries from edsim run files"};
    app.set_version_flag("--version", "edstat " + common::tools_version());
    app.require_subcommand(1);
    Options o;
    add_run_commands(app, o);
    add_fit_command(app, o);
    add_track_command(app, o);
    app.get_subcommand("balance")->add_option("--blocks", o.balance_blocks, "blocks of production for the errors (default 10)")
        ->check(CLI::Range(2, 100000));
    app.get_subcommand("balance")->add_flag("--wall-clock", o.balance_wall_clock,
                                            "add each run's collisions, wall seconds and collisions per second (not reproducible)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? common::exit_status::ok : common::exit_status::bad_input;
    }
    o.command = "edstat";
    for (int k = 1; k < argc; ++k) o.command += std::string(" ") + argv[k];
    o.gr_given = app.got_subcommand("q6") && app.get_subcommand("q6")->get_option("--gr")->count() > 0;
    const bool fit = app.got_subcommand("fit"), track = app.got_subcommand("track");
    const std::vector<std::string> inputs = fit ? std::vector<std::string>{o.fit_input} : o.inputs;
    try {
        const std::vector<std::string> outputs = outputs_of(o);
        if (track && (o.output == "-" || std::filesystem::exists(std::filesystem::symlink_status(o.output))))
            throw common::BadPath(o.output + ": exists (or is '-'); edstat track writes a new folder: remove it or name another");
        check_outputs(outputs, inputs);
        analysis::check_input_files(inputs, fit ? "table" : track ? "track table" : "run file");
        const auto locks = lock_outputs(outputs);
        if (fit) run_fit(o);
        else if (track) run_track(o);
        else if (app.got_subcommand("q6")) run_q6(o);
        else if (app.got_subcommand("balance")) run_balance(o);
        else run_reduction(o, app.got_subcommand("vacf"), app.got_subcommand("msd"));
    } catch (const analysis::InputError& e) {
        return fail(common::exit_status::bad_input, e.what());
    } catch (const common::BadPath& e) {
        return fail(common::exit_status::bad_input, e.what());
    } catch (const common::h5::Error& e) {
        return fail(common::exit_status::bad_input, e.what());
    } catch (const common::WriteFailed& e) {
        return fail(common::exit_status::write_failed, e.what());
    } catch (const common::OutputBusy& e) {
        return fail(common::exit_status::busy, e.what());
    } catch (const std::exception& e) {
        const std::string message = std::string("internal error (please report it): ") + e.what();
        return fail(common::exit_status::internal_error, message.c_str());
    }
    return common::exit_status::ok;
}
