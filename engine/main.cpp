// edsim: the command-line face of the engine. Errors in what the user gave (config, paths) exit
// with status 2 and one message; failures of the dynamics (overlap, collapse) exit with status 3.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "config.hpp"
#include "run.hpp"
#include "run_file.hpp"

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_run_failed = 3;
constexpr int exit_interrupted = 130;

// Set by SIGINT and SIGTERM; the run saves a checkpoint at its next check and stops.
volatile int stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

// The output must be creatable before hours of simulation are spent on it.
void check_output_path(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path out(path);
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(dir))
        throw edmd::ConfigError(path + ": the output directory " + dir.string() + " does not exist");
    if (fs::is_directory(out)) throw edmd::ConfigError(path + ": the output path is a directory");
    if (access(dir.c_str(), W_OK) != 0)
        throw edmd::ConfigError(path + ": the output directory " + dir.string() + " is not writable");
    // Create and remove the temporary file the run will write, so a path that cannot be written
    // (a read-only or virtual file system, even for root) is refused now, not after the run.
    const std::string probe = path + ".partial";
    std::FILE* file = std::fopen(probe.c_str(), "wx");
    if (file == nullptr) throw edmd::ConfigError(path + ": cannot create files there (" + probe + ")");
    std::fclose(file);
    std::remove(probe.c_str());
}

void print_keys() {
    std::cout << "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
    for (const auto& k : edmd::config_keys())
        std::cout << "| `[" << k.section << "] " << k.name << "` | " << k.unit << " | " << k.default_value << " | "
                  << k.allowed << " | " << k.meaning << " |\n";
}

int run_command(const std::string& config_path, const std::string& output_path, bool resume) {
    const edmd::RunConfig config = edmd::load_config(config_path);
    check_output_path(output_path);
    const edmd::CheckpointPolicy checkpoints{output_path + ".checkpoint", resume, &stop_requested};
    if (!resume && std::filesystem::exists(checkpoints.path))
        throw edmd::ConfigError(checkpoints.path + ": an unfinished run left this checkpoint; continue it with "
                                "--resume, or delete it to start afresh");
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    const bool terminal = isatty(STDERR_FILENO) != 0;
    auto progress = [&](std::int64_t done, std::int64_t total, double seconds) {
        if (!terminal || seconds <= 0) return;
        const double rate = static_cast<double>(done) / seconds;
        const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
        std::fprintf(stderr, "\redsim: %lld / %lld collisions, %.3g /s, ETA %.0f s   ",
                     static_cast<long long>(done), static_cast<long long>(total), rate, eta);
    };
    const edmd::RunResult run = edmd::execute_run(config, progress, checkpoints);
    if (terminal) std::fprintf(stderr, "\n");
    edmd::write_run_file(output_path, run);
    std::filesystem::remove(checkpoints.path);  // the run is complete: nothing left to resume
    const auto averages = edmd::production_averages(run);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::fprintf(stderr,
                 "edsim: %s: N=%lld phi=%.4g e=%.4g shear=%.4g: %lld collisions in %.2f s (%.3g /s; production %.3g /s), "
                 "T=%.6g, overlaps=%lld (max %.2g d), peak memory %ld KiB\n",
                 output_path.c_str(), static_cast<long long>(config.particles), config.packing_fraction,
                 config.restitution, config.shear_rate, static_cast<long long>(run.counters.collisions),
                 run.wall_seconds, static_cast<double>(run.counters.collisions) / run.wall_seconds,
                 run.production_wall_seconds > 0 ? static_cast<double>(run.production_collisions) / run.production_wall_seconds : 0.0,
                 averages.temperature, static_cast<long long>(run.counters.overlaps), run.counters.max_overlap,
                 usage.ru_maxrss);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"edsim: event-driven simulation of smooth inelastic hard spheres under Lees-Edwards shear"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "edsim " + edmd::engine_version());
    std::string config_path, output_path;
    CLI::App* run = app.add_subcommand("run", "run one simulation from a TOML config");
    run->add_option("config", config_path, "the run config (TOML)")->required();
    run->add_option("-o,--output", output_path, "the run file to write (HDF5)")->required();
    bool resume = false;
    run->add_flag("--resume", resume, "continue from the checkpoint OUTPUT.checkpoint of an interrupted run");
    app.add_subcommand("keys", "print the config keys with units, defaults and allowed ranges");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : exit_bad_input;
    }
    try {
        if (app.got_subcommand("keys")) {
            print_keys();
            return 0;
        }
        return run_command(config_path, output_path, resume);
    } catch (const edmd::ConfigError& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return exit_bad_input;
    } catch (const edmd::CheckpointError& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return exit_bad_input;
    } catch (const edmd::Interrupted& e) {
        std::fprintf(stderr, "\nedsim: %s; continue with: edsim run %s -o %s --resume\n", e.what(),
                     config_path.c_str(), output_path.c_str());
        return exit_interrupted;
    } catch (const edmd::SimulationError& e) {
        std::fprintf(stderr, "\nedsim: the run failed: %s\n", e.what());
        return exit_run_failed;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nedsim: error: %s\n", e.what());
        return 1;
    }
}
