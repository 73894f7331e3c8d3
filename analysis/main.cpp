// edstat: reduces run files to tables. Bad input (missing file, not a run file, missing dataset)
// exits with status 2 and one message naming it; no table is written then.
#include <CLI/CLI.hpp>

#include <cstdio>

#include <cmath>

#include "fit.hpp"
#include "reductions.hpp"
#include "table_reader.hpp"

int main(int argc, char** argv) {
    CLI::App app{"edstat: tables of psi(t), MSD and run summaries from edsim run files"};
    app.require_subcommand(1);
    std::vector<std::string> inputs;
    std::string output;
    const std::vector<std::pair<std::string, std::string>> commands = {
        {"vacf", "velocity autocorrelation psi_ij(t) with errors; run files of one state point are pooled"},
        {"msd", "affine-free mean squared displacement with errors and slopes; runs of one state point are pooled"},
        {"summary", "one row per run: T, pressure tensor, Z, collision rate, D, Q6, overlaps, speed"},
        {"q6", "planar q6 in the vorticity and shear planes with the noise floor, global Q6, crystal fraction"}};
    for (const auto& [name, help] : commands) {
        CLI::App* sub = app.add_subcommand(name, help);
        sub->add_option("runs", inputs, "run files")->required();
        sub->add_option("-o,--output", output, "the table to write")->required();
    }
    std::string gr_output;
    app.get_subcommand("q6")->add_option("--gr", gr_output, "also write the slabs' 2D g(r) to this table");
    bool no_wall_clock = false;
    app.get_subcommand("summary")->add_flag("--no-wall-clock", no_wall_clock,
                                            "leave out collisions_per_s and wall_s, so identical runs give identical bytes");
    std::string fit_input, fit_column, fit_model = "power", fit_window, fit_x = "t";
    bool fit_auto = false, fit_abs = false;
    double fit_below = INFINITY;
    CLI::App* fit = app.add_subcommand("fit", "weighted least-squares fit of one table column (power, exp, stretched)");
    fit->add_option("table", fit_input, "an edstat table")->required();
    fit->add_option("--column", fit_column, "the column to fit (its errors are COLUMN_err)")->required();
    fit->add_option("--model", fit_model, "power: A t^-alpha | exp: A exp(-t/tau) | stretched: A exp(-(t/tau)^beta)")
        ->check(CLI::IsMember({"power", "exp", "stretched"}));
    fit->add_option("--window", fit_window, "t1:t2, the range of the x column to fit");
    fit->add_option("--x", fit_x, "the x column (default t)");
    fit->add_flag("--auto", fit_auto, "fit where the column stands above three standard errors");
    fit->add_option("--below", fit_below, "with --auto: start the window where the column first falls below this value (the tail)");
    fit->add_flag("--abs", fit_abs, "fit the magnitude |C| (a tail that changes sign, e.g. a caged psi)");
    fit->add_option("-o,--output", output, "the fit table to write")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    std::string command = "edstat";
    for (int k = 1; k < argc; ++k) command += std::string(" ") + argv[k];
    try {
        if (app.got_subcommand("fit")) {
            const analysis::ReadTable input = analysis::read_table(fit_input);
            const auto x = input.column(fit_x), sigma = input.column(fit_column + "_err");
            auto y = input.column(fit_column);
            if (fit_abs)
                for (double& value : y) value = std::fabs(value);
            double t1 = 0.0, t2 = INFINITY;
            if (fit_auto) {
                std::tie(t1, t2) = analysis::significant_window(x, y, sigma, fit_below);
                if (t1 < 0) throw analysis::InputError(fit_input + ": column " + fit_column + " never stands 3 errors above 0" +
                                                   (std::isfinite(fit_below) ? " below " + std::to_string(fit_below) : std::string()));
            } else if (!fit_window.empty()) {
                const auto colon = fit_window.find(':');
                try {
                    if (colon == std::string::npos) throw std::invalid_argument("no colon");
                    t1 = std::stod(fit_window.substr(0, colon));
                    t2 = std::stod(fit_window.substr(colon + 1));
                } catch (const std::exception&) {
                    throw analysis::InputError("--window " + fit_window + " is not of the form t1:t2");
                }
            }
            const analysis::FitResult f = analysis::fit_model(fit_model, x, y, sigma, t1, t2);
            analysis::write_table(output, analysis::fit_table(f, command, fit_input, fit_abs ? "|" + fit_column + "|" : fit_column));
            return 0;
        }
        if (app.got_subcommand("q6")) {
            analysis::Table gr;
            const analysis::Table table = analysis::q6_table(inputs, command, gr_output.empty() ? nullptr : &gr);
            analysis::write_table(output, table);
            if (!gr_output.empty()) analysis::write_table(gr_output, gr);
            return 0;
        }
        const bool vacf = app.got_subcommand("vacf"), msd = app.got_subcommand("msd");
        std::vector<analysis::RunData> runs;
        for (const auto& path : inputs) runs.push_back(analysis::read_run(path, vacf, msd));
        const analysis::Table table = vacf ? analysis::vacf_table(runs, command)
                                      : msd ? analysis::msd_table(runs, command)
                                            : analysis::summary_table(runs, command, !no_wall_clock);
        analysis::write_table(output, table);
    } catch (const analysis::InputError& e) {
        std::fprintf(stderr, "edstat: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "edstat: error: %s\n", e.what());
        return 2;
    }
    return 0;
}
