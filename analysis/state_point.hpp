// The state point of a run, read from the config text stored in its run file. edsim stores its
// canonical config (every key spelled out), so a missing key means the file was not made by edsim
// or was damaged: it is refused, never filled in with a default.
#pragma once

#include <cstdint>
#include <string>

namespace analysis {

struct StatePoint {
    std::int64_t particles = 0;
    double packing_fraction = 0.0, restitution = 1.0, shear_rate = 0.0;
    double tc_time = 0.0;      // the TC model's window (0 = off)
    double temperature = 1.0;  // the initial temperature T0
    std::int64_t seed = 0;
};

// How a run was made, beside its state point: the start, the run's length and its sampling.
struct RunProtocol {
    std::string start, correlator;
    double equilibration = 0.0, production = 0.0;  // collisions per particle
    std::int64_t blocks = 0;
    double interval = 0.0, thermo_interval = 0.0, snapshot_interval = 0.0;  // tau
};

// Parses the protocol from `config_text`, with the errors of parse_state_point.
RunProtocol parse_run_protocol(const std::string& config_text, const std::string& path);

// Parses the state point from `config_text`; throws InputError naming `path` and the missing or
// unusable key when the text is not TOML or lacks a state key.
StatePoint parse_state_point(const std::string& config_text, const std::string& path);

// Empty when `a` and `b` are one state point (every key but the seed equal); otherwise the first
// key that differs with both values, e.g. "tc_time 0 against 0.0001".
std::string state_point_difference(const StatePoint& a, const StatePoint& b);

}  // namespace analysis
