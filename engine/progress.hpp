// Progress lines of a run on stderr. On a terminal one line is redrawn in place; elsewhere (nohup,
// sbatch, tee, make -j) a whole line is written every `interval` seconds of wall time and at each
// change of phase, naming the run, so that interleaved lines of parallel runs stay readable:
//   edsim: out/paper/runs/x.h5: production 42.0 %, 1.01e+06 collisions/s, ETA 83 s
// The ETA comes from the rate since the previous line, not the whole run, and a rate that has
// fallen far below its best is called out: a system that clusters or collapses slows down.
#pragma once

#include <cstdint>
#include <string>

namespace edmd {

class ProgressReporter {
public:
    // `equilibration` collisions come first, then production up to `total`.
    ProgressReporter(std::string run_name, std::int64_t equilibration, std::int64_t total, bool terminal,
                     double interval_seconds = 30.0);
    // Called often (every few thousand collisions) with the collisions done and the wall seconds.
    void update(std::int64_t done, double seconds);
    // Called during the compressed start with the packing fraction reached so far, of `target`.
    void start(double packing_fraction, double target, double seconds);
    // Ends a redrawn terminal line.
    void finish();

    // The text of a progress line (without the leading "edsim: " and the newline), for tests.
    static std::string describe(const std::string& run_name, const std::string& phase, double percent, double rate,
                                double eta_seconds, double slowdown);

private:
    void print(const std::string& line);

    std::string run_name_;
    std::int64_t equilibration_, total_;
    bool terminal_;
    double interval_;
    std::string last_phase_;
    std::int64_t last_done_ = 0;
    double last_seconds_ = 0.0, last_line_seconds_ = -1.0;
    double best_rate_ = 0.0;
    bool drew_ = false;
};

}  // namespace edmd
