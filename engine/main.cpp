// edsim: the command-line face of the engine. Exit statuses (README, "Exit statuses"): 2 for what
// the user gave (config, paths), 3 when the dynamics fail (overlap, collapse), 4 when the output
// cannot be written (disk full), 5 when another live process writes the same output, 130 when
// stopped by a signal after saving a checkpoint.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "config_file.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "run.hpp"
#include "run_file.hpp"

namespace {

namespace status = common::exit_status;

// Set by SIGINT and SIGTERM; the run saves a checkpoint at its next check and stops.
volatile int stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

// The files a run writes beside its output: none of them may be the config.
void check_config_is_not_written(const std::string& config_path, const std::string& output_path) {
    struct stat config {};
    if (::stat(config_path.c_str(), &config) != 0) return;
    for (const std::string suffix : {"", ".partial", ".checkpoint", ".checkpoint.partial", ".lock"}) {
        struct stat other {};
        const std::string path = output_path + suffix;
        if (::stat(path.c_str(), &other) == 0 && other.st_dev == config.st_dev && other.st_ino == config.st_ino)
            throw common::BadPath(path + ": the run would write over its own config " + config_path);
    }
}

// The output must be creatable before hours of simulation are spent on it. Called with the lock
// held, so a temporary file found here was left by a writer that died: it is replaced.
void probe_output(const std::string& path) {
    const std::string probe = common::partial_path(path);
    std::remove(probe.c_str());
    std::FILE* file = std::fopen(probe.c_str(), "wx");
    if (file == nullptr) throw common::BadPath(path + ": cannot create files there (" + probe + ")");
    std::fclose(file);
    std::remove(probe.c_str());
}

void print_keys() {
    std::cout << "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
    for (const auto& k : edmd::config_keys())
        std::cout << "| `[" << k.section << "] " << k.name << "` | " << k.unit << " | " << k.default_value << " | "
                  << k.allowed << " | " << k.meaning << " |\n";
}

// User and system CPU seconds of the whole process, every thread's (a run resumed counts its own).
double cpu_seconds(const rusage& usage) {
    auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

void print_summary(const std::string& output_path, const edmd::RunConfig& config, const edmd::RunResult& run) {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);  // every thread's
    if (run.channel) {
        // The channel's steady state: the rough wall carries the weight of the free spheres.
        const auto& record = *run.channel;
        const double duration = run.final.time - run.production_start.time;
        const double bead_force = record.sums.empty() ? 0.0 : record.sums.back().bead_impulse.x / (record.times.back() - run.production_start.time);
        std::fprintf(stderr,
                     "edsim: %s: channel of %zu free spheres, %zu beads, phi=%.4g e=%.4g g=%.4g: %lld collisions in %.2f s "
                     "(%.3g /s), production %.4g tau, weight %.6g, rough wall's shear force %.6g, overlaps=%lld (max %.2g d), "
                     "peak memory %ld KiB\n",
                     output_path.c_str(), record.kept.size(), record.scene.beads.size(), config.packing_fraction,
                     config.restitution, config.gravity, static_cast<long long>(run.counters.collisions), run.wall_seconds,
                     static_cast<double>(run.counters.collisions) / run.wall_seconds, duration,
                     static_cast<double>(record.kept.size()) * config.gravity, bead_force,
                     static_cast<long long>(run.counters.overlaps), run.counters.max_overlap, usage.ru_maxrss);
        return;
    }
    const auto averages = edmd::production_averages(run);
    std::fprintf(stderr,
                 "edsim: %s: N=%lld phi=%.4g e=%.4g shear=%.4g: %lld collisions in %.2f s (%.3g /s; production %.3g /s; "
                 "start %.2f s), T=%.6g, overlaps=%lld (max %.2g d), peak memory %ld KiB (correlator %.0f B per sphere), "
                 "cpu %.2f s on %d thread%s\n",
                 output_path.c_str(), static_cast<long long>(config.particles), config.packing_fraction,
                 config.restitution, config.shear_rate, static_cast<long long>(run.counters.collisions),
                 run.wall_seconds, static_cast<double>(run.counters.collisions) / run.wall_seconds,
                 run.production_wall_seconds > 0 ? static_cast<double>(run.production_collisions) / run.production_wall_seconds : 0.0,
                 run.start_wall_seconds,
                 averages.temperature, static_cast<long long>(run.counters.overlaps), run.counters.max_overlap,
                 usage.ru_maxrss, static_cast<double>(run.correlator_bytes) / static_cast<double>(config.particles),
                 cpu_seconds(usage), run.threads, run.threads == 1 ? "" : "s");
}

struct RunRequest {
    std::string config_path, output_path;
    bool resume = false, quiet = false;
    edmd::RunResources resources;
};

int run_command(const RunRequest& request) {
    const std::string& output_path = request.output_path;
    common::check_input_file(request.config_path, "config");
    const edmd::RunConfig config = edmd::load_config(request.config_path);
    std::vector<std::string> inputs = {request.config_path};
    if (config.start == "file") inputs.push_back(config.start_file_path);  // a run may not write over its start
    common::check_output_path(output_path, inputs);
    check_config_is_not_written(request.config_path, output_path);
    const common::OutputLock lock(output_path);
    probe_output(output_path);
    const edmd::CheckpointPolicy checkpoints{output_path + ".checkpoint", request.resume, &stop_requested};
    if (!request.resume && std::filesystem::exists(checkpoints.path))
        throw edmd::ConfigError(checkpoints.path + ": an unfinished run left this checkpoint; continue it with: edsim run " +
                                request.config_path + " -o " + output_path + " --resume; or delete " +
                                checkpoints.path + " to start afresh");
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    edmd::ProgressReporter reporter(output_path, config.equilibration_collisions(),
                                    config.equilibration_collisions() + config.production_collisions(),
                                    isatty(STDERR_FILENO) != 0);
    edmd::ProgressFn progress;
    edmd::StartProgressFn start_progress;
    if (!request.quiet) {
        progress = [&](std::int64_t done, std::int64_t, double seconds) { reporter.update(done, seconds); };
        start_progress = [&](double phi, double seconds) { reporter.start(phi, config.packing_fraction, seconds); };
    }
    edmd::RunResult run;
    try {
        run = edmd::execute_run(config, progress, checkpoints, start_progress, request.resources);
    } catch (const edmd::SimulationError&) {
        reporter.finish();
        // A failed run is a result, not an unfinished one: its checkpoint would only lead the
        // next attempt to the same failure, so it goes.
        std::filesystem::remove(checkpoints.path);
        throw;
    }
    reporter.finish();
    edmd::write_run_file(output_path, run);
    std::filesystem::remove(checkpoints.path);  // the run is complete: nothing left to resume
    print_summary(output_path, config, run);
    return status::ok;
}

}  // namespace

int main(int argc, char** argv) {
    common::ignore_file_size_signal();
    CLI::App app{"edsim: event-driven simulation of smooth inelastic hard spheres under Lees-Edwards shear"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "edsim " + edmd::engine_version());
    RunRequest request;
    CLI::App* run = app.add_subcommand("run", "run one simulation from a TOML config");
    run->add_option("config", request.config_path, "the run config (TOML)")->required();
    run->add_option("-o,--output", request.output_path, "the run file to write (HDF5)")->required();
    run->add_flag("--resume", request.resume, "continue from the checkpoint OUTPUT.checkpoint of an interrupted run");
    run->add_flag("-q,--quiet", request.quiet, "no progress lines (the summary at the end and errors remain)");
    run->add_option("--threads", request.resources.threads,
                    "cores the run may use: 2 sums the correlator on a second thread while the engine goes on "
                    "(the same bytes as 1; resume with the number the run started with)")
        ->check(CLI::Range(1, 2))
        ->capture_default_str();
    app.add_subcommand("keys", "print the config keys with units, defaults and allowed ranges");
    std::string checked_path;
    CLI::App* check = app.add_subcommand("check", "validate a config without running it (exit 0 if it would run)");
    check->add_option("config", checked_path, "the run config (TOML)")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? status::ok : status::bad_input;
    }
    try {
        if (app.got_subcommand("keys")) {
            print_keys();
            return status::ok;
        }
        if (app.got_subcommand("check")) {
            common::check_input_file(checked_path, "config");
            edmd::load_config(checked_path);
            std::printf("%s: a valid config\n", checked_path.c_str());
            return status::ok;
        }
        return run_command(request);
    } catch (const edmd::ConfigError& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return status::bad_input;
    } catch (const common::BadPath& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return status::bad_input;
    } catch (const edmd::CheckpointError& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return status::bad_input;
    } catch (const common::OutputBusy& e) {
        std::fprintf(stderr, "edsim: error: %s\n", e.what());
        return status::busy;
    } catch (const common::WriteFailed& e) {
        std::fprintf(stderr, "\nedsim: error: the output could not be written: %s; nothing is left under its name%s\n",
                     e.what(),
                     std::filesystem::exists(request.output_path + ".checkpoint")
                         ? ", and the last checkpoint is kept: free some space and resume with --resume"
                         : "");
        return status::write_failed;
    } catch (const edmd::Interrupted& e) {
        if (std::filesystem::exists(request.output_path + ".checkpoint"))
            std::fprintf(stderr, "\nedsim: %s; continue with: edsim run %s -o %s --resume\n", e.what(),
                         request.config_path.c_str(), request.output_path.c_str());
        else
            std::fprintf(stderr, "\nedsim: %s; nothing was saved yet: run it again to start afresh\n", e.what());
        return status::interrupted;
    } catch (const edmd::SimulationError& e) {
        std::fprintf(stderr, "\nedsim: the run failed: %s\n", e.what());
        return status::run_failed;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "\nedsim: internal error: %s\n", e.what());
        return status::internal_error;
    }
}
