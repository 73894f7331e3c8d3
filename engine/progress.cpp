#include "progress.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace edmd {

namespace {

// A rate below this fraction of the best one seen is reported as a slowdown.
constexpr double slowdown_reported = 4.0;

}  // namespace

ProgressReporter::ProgressReporter(std::string run_name, std::int64_t equilibration, std::int64_t total, bool terminal,
                                   double interval_seconds)
    : run_name_(std::move(run_name)), equilibration_(equilibration), total_(total), terminal_(terminal),
      interval_(interval_seconds) {}

std::string ProgressReporter::describe(const std::string& run_name, const std::string& phase, double percent,
                                       double rate, double eta_seconds, double slowdown) {
    char text[256];
    std::snprintf(text, sizeof text, "%s: %s %.1f %%, %.3g collisions/s, ETA %.0f s", run_name.c_str(), phase.c_str(),
                  percent, rate, eta_seconds);
    std::string line = text;
    if (slowdown >= slowdown_reported) {
        std::snprintf(text, sizeof text,
                      "; SLOWING: %.0fx slower than its best rate (the system may be clustering or near inelastic "
                      "collapse; with the TC model a large tc_time makes collisions cheap but many)",
                      slowdown);
        line += text;
    }
    return line;
}

void ProgressReporter::update(std::int64_t done, double seconds) {
    const std::string phase = done < equilibration_ ? "equilibration" : "production";
    const bool phase_changed = phase != last_phase_;
    const bool due = terminal_ || last_line_seconds_ < 0 || seconds - last_line_seconds_ >= interval_;
    if (!phase_changed && !due) return;
    const double span = seconds - last_seconds_;
    const double rate = span > 0 ? static_cast<double>(done - last_done_) / span
                                 : (seconds > 0 ? static_cast<double>(done) / seconds : 0.0);
    // The best rate counts only spans long enough to mean something.
    if (span >= 0.5 * std::min(interval_, 1.0)) best_rate_ = std::max(best_rate_, rate);
    const double slowdown = rate > 0 && best_rate_ > 0 ? best_rate_ / rate : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    const double percent = total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
    print(describe(run_name_, phase, percent, rate, eta, slowdown));
    last_phase_ = phase;
    last_line_seconds_ = seconds;
    if (!terminal_ || span >= interval_ || last_done_ == 0) {
        last_done_ = done;
        last_seconds_ = seconds;
    }
}

void ProgressReporter::start(double packing_fraction, double target, double seconds) {
    const bool first = last_phase_ != "start";
    if (!terminal_ && !first && seconds - last_line_seconds_ < interval_) return;
    char text[256];
    std::snprintf(text, sizeof text, "%s: compressed start, phi = %.4f of %.4f after %.0f s", run_name_.c_str(),
                  packing_fraction, target, seconds);
    print(text);
    last_phase_ = "start";
    last_line_seconds_ = seconds;
}

void ProgressReporter::print(const std::string& line) {
    if (terminal_) {
        std::fprintf(stderr, "\redsim: %s   ", line.c_str());
        drew_ = true;
    } else {
        std::fprintf(stderr, "edsim: %s\n", line.c_str());
    }
    std::fflush(stderr);
}

void ProgressReporter::finish() {
    if (drew_) std::fprintf(stderr, "\n");
    drew_ = false;
}

}  // namespace edmd
