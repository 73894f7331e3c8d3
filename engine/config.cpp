#include "config.hpp"
#include "hard_spheres.hpp"
#include "tuning.hpp"

// GCC 12 warns wrongly about std::string concatenation here (GCC bug 105651, fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <variant>

namespace edmd {

namespace {

// One key: where it lives, how it is documented and checked, and which field it fills.
struct KeySpec {
    const char* section;
    const char* name;
    const char* unit;
    const char* meaning;
    std::variant<double RunConfig::*, std::int64_t RunConfig::*, std::string RunConfig::*> field;
    double lo, hi;        // allowed range for numbers
    bool lo_open, hi_open;
    std::vector<std::string> choices;  // allowed values for text keys
    const char* free_text = nullptr;   // a text key without choices: what it may hold, for `edsim keys`
    bool file_start_only = false;      // a key of start = "file", refused and left out of the text otherwise
    bool camera_only = false;          // a key of the virtual camera, left out of the text while camera_frames = 0
    bool channel_only = false;         // a key of the channel scene, refused and left out of the text otherwise
};

constexpr double inf = std::numeric_limits<double>::infinity();

const std::vector<KeySpec>& specs() {
    static const std::vector<KeySpec> table = {
        {"system", "particles", "1", "number of spheres N; the FCC start needs N = 4k^3",
         &RunConfig::particles, 32, 1e8, false, false, {}},
        {"system", "packing_fraction", "1", "packing fraction phi = N pi d^3 / (6 V)",
         &RunConfig::packing_fraction, 1e-3, 0.7, false, false, {}},
        {"system", "start", "-", "initial positions: fcc = face-centred cubic lattice; compressed = random at phi <= 0.25, grown to phi (Lubachevsky-Stillinger); file = a frame of start_file, whose N, phi and (when it holds velocities) temperature the run takes",
         &RunConfig::start, 0, 0, false, false, {"fcc", "compressed", "file"}},
        {"system", "start_file", "-", "start = file: the H5MD or XYZ file to start from; a relative path is found from the config's folder",
         &RunConfig::start_file, 0, 0, false, false, {}, "a path", true},
        {"system", "start_frame", "1", "start = file: which frame of start_file; 0 = the first, -1 = the last, -k = the k-th from the end",
         &RunConfig::start_frame, -1e9, 1e9, false, false, {}, nullptr, true},
        {"system", "start_file_sha256", "-", "start = file: SHA-256 of start_file, which edsim writes into the canonical config; when stated, the file must have it",
         &RunConfig::start_file_sha256, 0, 0, false, false, {}, "64 hex digits, or empty", true},
        {"system", "growth_rate", "d/tau", "compressed start: rate at which the diameters grow; slower gives a more relaxed packing",
         &RunConfig::growth_rate, 0, 1, true, false, {}},
        {"system", "temperature", "m d^2/tau^2", "initial temperature T0 (velocities rescaled to it exactly); start = file with velocities: the file's, which are kept as they are",
         &RunConfig::temperature, 1e-6, 1e6, false, false, {}},
        {"dynamics", "restitution", "1", "normal coefficient of restitution e; 1 = elastic",
         &RunConfig::restitution, 0, 1, true, false, {}},
        {"dynamics", "shear_rate", "1/tau", "Lees-Edwards shear rate; 0 = plain periodic box; the images' speed shear_rate * L may be at most 1000 times the thermal speed sqrt(temperature)",
         &RunConfig::shear_rate, 0, 100, false, false, {}},
        {"dynamics", "tc_time", "tau", "TC model (Luding & McNamara): e = 1 within tc_time of a sphere's previous collision; 0 = off",
         &RunConfig::tc_time, 0, inf, false, true, {}},
        {"run", "seed", "1", "seed of the GSL mt19937 generator for the initial velocities",
         &RunConfig::seed, 0, 4294967295.0, false, false, {}},
        {"run", "equilibration", "collisions/particle", "length of the equilibration phase (total collisions / N)",
         &RunConfig::equilibration, 0, 1e9, false, false, {}},
        {"run", "production", "collisions/particle", "length of the averaged production phase (total collisions / N)",
         &RunConfig::production, 0, 1e9, true, false, {}},
        {"run", "blocks", "1", "production blocks for error bars",
         &RunConfig::blocks, 1, 100000, false, false, {}},
        {"run", "overlap_tolerance", "d", "largest overlap a run may show before it stops with an error",
         &RunConfig::overlap_tolerance, 0, 0.1, true, false, {}},
        {"run", "neighbours", "-", "how collision partners are found: cells = cell lists; lists = neighbour lists (at rest only); auto = lists at rest from phi = 0.4 up, else cells. Changes the bytes of a run, not its physics",
         &RunConfig::neighbours, 0, 0, false, false, {"auto", "cells", "lists"}},
        {"run", "neighbour_shell", "d", "shell of the neighbour lists: a sphere's list holds those whose shell centres are within 1 + shell of its own; 0 = 2.8 sqrt(Enskog mean free path); from 65536 spheres on at phi < 0.545, 4.5 sqrt(...); never above 0.9",
         &RunConfig::neighbour_shell, 0, 0.9, false, false, {}},
        {"run", "checkpoint_interval", "collisions/particle", "collisions per particle between checkpoints (RUN.h5.checkpoint); 0 = none",
         &RunConfig::checkpoint_interval, 0, 1e9, false, false, {}},
        {"sample", "interval", "tau", "time between samples for the velocity autocorrelation and the MSD; at least 1/1000 of the Enskog mean free time at the initial temperature",
         &RunConfig::interval, 0, inf, true, true, {}},
        {"sample", "thermo_interval", "tau", "time between thermo records (T, energy, pressure tensor, work, dissipation); at most 10^7 records in the production phase (estimated at the initial temperature)",
         &RunConfig::thermo_interval, 0, inf, true, true, {}},
        {"sample", "snapshot_interval", "tau", "time between stored snapshots of positions and velocities; at most 4 GiB of snapshots in the production phase (estimated at the initial temperature)",
         &RunConfig::snapshot_interval, 0, inf, true, true, {}},
        {"sample", "correlator", "-", "multitau = log-spaced lags at fixed memory; exact = every lag up to exact_lags; off",
         &RunConfig::correlator, 0, 0, false, false, {"multitau", "exact", "off"}},
        {"sample", "exact_lags", "samples", "number of lags of the exact correlator",
         &RunConfig::exact_lags, 1, 1000000, false, false, {}},
        {"sample", "multitau_levels", "1", "levels of the multiple-tau correlator (longest lag ~ points * averaging^(levels-1))",
         &RunConfig::multitau_levels, 1, 60, false, false, {}},
        {"sample", "multitau_points", "1", "values per level of the multiple-tau correlator",
         &RunConfig::multitau_points, 4, 1024, false, false, {}},
        {"sample", "multitau_averaging", "1", "m: level l correlates lags j m^l (positions decimated, velocities averaged over m^l samples)",
         &RunConfig::multitau_averaging, 2, 16, false, false, {}},
        {"sample", "camera_frames", "1", "the virtual camera: frames of every sphere's continuous (unwrapped) centre and true velocity, camera_interval apart from the start of production, stored as a track table in the run file (/results/camera); 0 = off; at most 2 GiB of frames (120 B per sphere and frame, counting their writing)",
         &RunConfig::camera_frames, 0, 1e9, false, false, {}, nullptr, false, true},
        {"sample", "camera_interval", "tau", "camera_frames > 0: the time between camera frames",
         &RunConfig::camera_interval, 0, inf, true, true, {}, nullptr, false, true},
        {"sample", "camera_noise", "d", "camera_frames > 0: the standard deviation of the Gaussian noise on each coordinate of a camera frame's centres (a tracking experiment's accuracy, d/20 in the paper's); the true velocities stay exact",
         &RunConfig::camera_noise, 0, 0.5, false, false, {}, nullptr, false, true},
        {"scene", "geometry", "-", "periodic = the cubic periodic box (Lees-Edwards under shear); channel = the experiment's scene (engine/channel.hpp): the start's box of edge L with walls across y, a plate at y = 0 and a flat smooth wall at y = L, x and z periodic, gravity along x; rough_wall = beads: a random monolayer of fixed beads on the plate (seed + 1) and the start's spheres with 1 <= y <= L - 1 lifted by d/2; smooth: the start's spheres with d/2 <= y <= L - d/2",
         &RunConfig::geometry, 0, 0, false, false, {"periodic", "channel"}, nullptr, false, false, true},
        {"scene", "gravity", "d/tau^2", "geometry = channel: the acceleration along x, the flow direction; 0 = none (between smooth walls gravity only carries the whole along: it drops out of every relative motion)",
         &RunConfig::gravity, 0, 1000, false, false, {}, nullptr, false, false, true},
        {"scene", "rough_wall", "-", "geometry = channel: beads = the plate carries a rough layer of fixed beads of diameter d; smooth = a flat smooth plate (no shear: the unsheared counterpart)",
         &RunConfig::rough_wall, 0, 0, false, false, {"beads", "smooth"}, nullptr, false, false, true},
    };
    return table;
}

// The shortest text that reads back as the same double (std::to_chars), so canonical configs are
// both exact and readable.
std::string format_real(double value) {
    char text[64];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    std::string s(text, end);
    // Keep reals recognisable as floats in TOML ("1" would read back as an integer).
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

std::string format_range(const KeySpec& spec) {
    if (spec.free_text != nullptr) return spec.free_text;
    if (!spec.choices.empty()) {
        std::string s;
        for (const auto& c : spec.choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
        return s;
    }
    auto bound = [](double v) {
        if (std::isinf(v)) return std::string("inf");
        char text[64];
        return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
    };
    const bool integer = std::holds_alternative<std::int64_t RunConfig::*>(spec.field);
    if (integer)
        return std::to_string(static_cast<long long>(spec.lo)) + " .. " + std::to_string(static_cast<long long>(spec.hi));
    return std::string(spec.lo_open ? "(" : "[") + bound(spec.lo) + ", " + bound(spec.hi) +
           (spec.hi_open ? ")" : "]");
}

std::string key_name(const KeySpec& spec) {
    return std::string("[") + spec.section + "] " + spec.name;
}

bool in_range(const KeySpec& spec, double v) {
    if (std::isnan(v)) return false;
    const bool lo_ok = spec.lo_open ? v > spec.lo : v >= spec.lo;
    const bool hi_ok = spec.hi_open ? v < spec.hi : v <= spec.hi;
    return lo_ok && hi_ok;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
    throw ConfigError(source + ": " + what);
}

void read_key(RunConfig& config, const KeySpec& spec, const toml::node& node, const std::string& source) {
    const std::string where = key_name(spec);
    std::visit(
        [&](auto member) {
            using Field = std::remove_cvref_t<decltype(config.*member)>;
            if constexpr (std::is_same_v<Field, double>) {
                auto value = node.value<double>();  // integers are accepted for reals
                if (!value) fail(source, where + " must be a number, allowed " + format_range(spec));
                if (!in_range(spec, *value))
                    fail(source, where + " = " + format_real(*value) + " is outside the allowed range " +
                                     format_range(spec));
                config.*member = *value;
            } else if constexpr (std::is_same_v<Field, std::int64_t>) {
                std::optional<std::int64_t> value;
                if (node.is_integer()) value = node.value<std::int64_t>();
                else if (auto real = node.value<double>(); real && std::floor(*real) == *real &&
                                                           std::fabs(*real) < 9e15)
                    value = static_cast<std::int64_t>(*real);  // 2e4-style integers
                if (!value) fail(source, where + " must be a whole number, allowed " + format_range(spec));
                if (!in_range(spec, static_cast<double>(*value)))
                    fail(source, where + " = " + std::to_string(*value) + " is outside the allowed range " +
                                     format_range(spec));
                config.*member = *value;
            } else {
                auto value = node.value<std::string>();
                bool ok = value.has_value();
                if (ok && spec.free_text == nullptr) {
                    ok = false;
                    for (const auto& c : spec.choices) ok = ok || (*value == c);
                }
                if (!ok)
                    fail(source, where + " = " + (value ? "\"" + *value + "\"" : std::string("(not text)")) +
                                     " is not allowed; allowed " + format_range(spec));
                config.*member = *value;
            }
        },
        spec.field);
}

// A TOML basic string: quotes, backslashes and control characters escaped, so that any path reads
// back as itself.
std::string toml_string(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (byte < 32 || byte == 127) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04X", byte);
            out += escaped;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::string value_text(const RunConfig& config, const KeySpec& spec) {
    return std::visit(
        [&](auto member) -> std::string {
            using Field = std::remove_cvref_t<decltype(config.*member)>;
            if constexpr (std::is_same_v<Field, double>) return format_real(config.*member);
            else if constexpr (std::is_same_v<Field, std::int64_t>) return std::to_string(config.*member);
            else return toml_string(config.*member);
        },
        spec.field);
}

}  // namespace

double RunConfig::box_length() const {
    if (start_box_length > 0.0) return start_box_length;
    return common::box_length(static_cast<double>(particles), packing_fraction);
}

double RunConfig::number_density() const { return common::number_density(packing_fraction); }

std::int64_t RunConfig::equilibration_collisions() const {
    return std::llround(equilibration * static_cast<double>(particles));
}

std::int64_t RunConfig::production_collisions() const {
    return std::llround(production * static_cast<double>(particles));
}

namespace {

// The Enskog mean free time 1/ω, ω = 4 ρ d² g(1) √(π T), at the initial temperature: the time
// scale against which sampling intervals and run durations are judged before a run starts.
double enskog_mean_free_time(const RunConfig& config) {
    return common::enskog_mean_free_time(config.packing_fraction, config.temperature);
}

// Limits on what a run stores and how often it samples, so that a config is refused at once rather
// than loop for ever (an interval below the clock's resolution) or fill the memory hours later.
constexpr double finest_interval_per_mean_free_time = 1e-3;
constexpr double most_thermo_records = 1e7;
constexpr double most_snapshot_bytes = 4.0 * (1 << 30);
constexpr double snapshot_bytes_per_sphere = 3 * 8 + 3 * 8 + 3 * 4;  // position, velocity, image
// The box may hold at most this many cells of the cell list (about 4 GB of cell slots).
constexpr double most_cells = 1e8;

}  // namespace

void check_sampling(const RunConfig& config, const std::string& source) {
    const double mean_free_time = enskog_mean_free_time(config);
    const double finest = finest_interval_per_mean_free_time * mean_free_time;
    // Production time if the temperature stays at its initial value: collisions per particle × the
    // mean free time / 2 (each collision ends two free flights).
    const double duration = config.production * 2.0 * mean_free_time;
    auto at_least = [&](const char* key, double value, double minimum, const std::string& why) {
        if (!(value >= minimum))
            fail(source, std::string("[sample] ") + key + " = " + format_real(value) +
                             " is below the allowed minimum " + format_real(minimum) + " tau (" + why + ")");
    };
    const std::string per_flight = "1/1000 of the Enskog mean free time " + format_real(mean_free_time) +
                                   " tau at the initial temperature";
    if (config.correlator != "off") at_least("interval", config.interval, finest, per_flight);
    at_least("thermo_interval", config.thermo_interval, std::max(finest, duration / most_thermo_records),
             per_flight + ", and at most 10^7 records over the production's estimated " + format_real(duration) + " tau");
    const double frame_bytes = snapshot_bytes_per_sphere * static_cast<double>(config.particles);
    at_least("snapshot_interval", config.snapshot_interval,
             std::max(finest, duration * frame_bytes / most_snapshot_bytes),
             per_flight + ", and at most 4 GiB of snapshots over the production's estimated " + format_real(duration) +
                 " tau");
}

// Hard spheres melt at φ = 0.545 (Hoover & Ree 1968; the fluid freezes from 0.494).
constexpr double melting_packing_fraction = 0.545;

Dynamics make_dynamics(const RunConfig& config) {
    Dynamics d;
    d.box_length = config.box_length();
    d.restitution = config.restitution;
    d.shear_rate = config.shear_rate;
    d.tc_time = config.tc_time;
    d.overlap_tolerance = config.overlap_tolerance;
    d.neighbour_shell = neighbour_shell_for(config);
    return d;
}

double neighbour_shell_for(const RunConfig& config) {
    const bool lists = config.shear_rate == 0.0 &&
                       (config.neighbours == "lists" || (config.neighbours == "auto" && config.packing_fraction >= 0.4));
    if (!lists) return 0.0;
    if (config.neighbour_shell > 0.0) return config.neighbour_shell;
    const double phi = config.packing_fraction;
    const double contact = common::carnahan_starling_contact(phi);
    const double mean_free_path = 1.0 / (std::sqrt(2.0) * std::numbers::pi * config.number_density() * contact);
    // Beyond the cache a rebuild (27 cells of centres, every old neighbour's list) misses memory
    // many times, while a scan's extra neighbours are few lines more: in a fluid wider shells pay.
    // Above melting (φ = 0.545) spheres stay in their cages, rebuilds are rare at any shell, and a
    // wider one only lengthens the scans.
    const bool wide = config.particles >= cache_resident_spheres && phi < melting_packing_fraction;
    const double factor = wide ? 4.5 : 2.8;
    return std::min(0.9, factor * std::sqrt(mean_free_path));
}

void validate(const RunConfig& config, const std::string& source) {
    const auto k = std::llround(std::cbrt(static_cast<double>(config.particles) / 4.0));
    if (config.start == "fcc" && 4 * k * k * k != config.particles)
        fail(source, "[system] particles = " + std::to_string(config.particles) +
                         " is not 4k^3 (32, 108, 256, 500, 864, 1372, 2048, 4000, ...), which the fcc start needs");
    if (config.start == "compressed" && config.packing_fraction > 0.62)
        fail(source, "[system] packing_fraction = " + format_real(config.packing_fraction) +
                         " is beyond what the compressed start reaches (at most 0.62: growth jams near random close "
                         "packing, 0.64)");
    // The cell list needs at least 3 cells of width >= d along each edge.
    if (config.box_length() < 3.0)
        fail(source, "[system] particles = " + std::to_string(config.particles) +
                         " at packing_fraction = " + format_real(config.packing_fraction) +
                         " gives a box edge of " + format_real(config.box_length()) +
                         " d; at least 3 d is needed: use more particles");
    const double L = config.box_length();
    if (L * L * L > most_cells)
        fail(source, "[system] packing_fraction = " + format_real(config.packing_fraction) + " with particles = " +
                         std::to_string(config.particles) + " gives a box of " + format_real(L) +
                         " d per edge, more than 10^8 cells of the cell list: the allowed minimum packing fraction "
                         "for this N is " + format_real(static_cast<double>(config.particles) * std::numbers::pi / (6.0 * most_cells)));
    // The images across y move at γ̇L; far beyond the thermal speed, spheres meet them at rates
    // whose collision intervals reach the clock's resolution within a few collisions.
    const double image_speed_ratio = config.shear_rate * L / std::sqrt(config.temperature);
    if (image_speed_ratio > 1000.0)
        fail(source, "[dynamics] shear_rate = " + format_real(config.shear_rate) + " moves the images at " +
                         format_real(config.shear_rate * L) + " d/tau, " + format_real(image_speed_ratio) +
                         " times the thermal speed sqrt(temperature); at most 1000 times is allowed, so shear_rate <= " +
                         format_real(1000.0 * std::sqrt(config.temperature) / L));
    check_sampling(config, source);
    if (config.neighbours == "lists" && config.shear_rate > 0.0)
        fail(source, "[run] neighbours = \"lists\" needs shear_rate = 0: under shear the images across the boundary "
                     "move, and the engine uses cell lists (neighbours = \"cells\" or \"auto\")");
    if (config.neighbours == "lists" && std::floor(config.box_length() / (1.0 + neighbour_shell_for(config))) < 3.0)
        fail(source, "[run] neighbours = \"lists\" needs a box edge of at least 3 (1 + neighbour_shell) = " +
                         format_real(3.0 * (1.0 + neighbour_shell_for(config))) + " d; this box is " +
                         format_real(config.box_length()) + " d: use more particles or neighbours = \"cells\"");
    if (config.multitau_points % config.multitau_averaging != 0 ||
        config.multitau_points < 2 * config.multitau_averaging)
        fail(source, "[sample] multitau_points = " + std::to_string(config.multitau_points) +
                         " must be a multiple of multitau_averaging = " + std::to_string(config.multitau_averaging) +
                         ", at least twice it");
    // The camera's frames stay in memory (and in checkpoints) until the run file is written, which
    // makes its columns beside them: 48 B a sphere and frame kept, 72 B more while written.
    constexpr double most_camera_bytes = 2.0 * (1 << 30), bytes_per_row = 120.0;
    const double camera_bytes = static_cast<double>(config.camera_frames) * static_cast<double>(config.particles) * bytes_per_row;
    if (camera_bytes > most_camera_bytes)
        fail(source, "[sample] camera_frames = " + std::to_string(config.camera_frames) + " of " +
                         std::to_string(config.particles) + " spheres is " + format_real(camera_bytes / (1 << 30)) +
                         " GiB; at most 2 GiB: camera_frames <= " +
                         std::to_string(static_cast<std::int64_t>(most_camera_bytes / (bytes_per_row * static_cast<double>(config.particles)))));
    if (config.geometry == "channel") {
        auto refuse = [&](bool bad, const std::string& what) {
            if (bad) fail(source, what + " is not allowed with [scene] geometry = \"channel\"");
        };
        refuse(config.start == "file", "[system] start = \"file\" (the channel is cut from an fcc or compressed start)");
        refuse(config.shear_rate != 0.0, "[dynamics] shear_rate = " + format_real(config.shear_rate) +
                                             " (the channel is sheared by gravity and its rough wall; 0 is allowed)");
        refuse(config.correlator != "off", "[sample] correlator = \"" + config.correlator +
                                               "\" (the channel's psi comes from its camera through edstat track; \"off\" is allowed)");
        refuse(config.neighbours == "lists", "[run] neighbours = \"lists\" (the channel uses cells)");
    }
    if (config.production_collisions() < config.blocks)
        fail(source, "[run] blocks = " + std::to_string(config.blocks) +
                         " is more than the production phase has collisions (" +
                         std::to_string(config.production_collisions()) + ")");
}

namespace {

// Line `number` (from 1) of `text` as a message shows it: at most 60 characters, bytes outside
// printable ASCII as \xNN, so that the key of a bad line is named even when TOML cannot parse it.
std::string quoted_line(const std::string& text, std::size_t number) {
    std::size_t begin = 0;
    for (std::size_t line = 1; line < number && begin != std::string::npos; ++line) {
        begin = text.find('\n', begin);
        if (begin != std::string::npos) ++begin;
    }
    if (begin == std::string::npos || begin >= text.size()) return "``";
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    std::string out = "`";
    for (std::size_t k = begin; k < end && k < begin + 60; ++k) {
        const auto c = static_cast<unsigned char>(text[k]);
        if (c >= 32 && c < 127) {
            out += static_cast<char>(c);
        } else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02X", c);
            out += hex;
        }
    }
    return out + (end > begin + 60 ? "...`" : "`");
}

}  // namespace

bool StatedConfig::states(const std::string& name) const {
    for (const std::string& key : stated)
        if (key == name) return true;
    return false;
}

StatedConfig read_config_keys(const std::string& toml_text, const std::string& source) {
    toml::table root;
    try {
        root = toml::parse(toml_text, source);
    } catch (const toml::parse_error& error) {
        const auto& where = error.source().begin;
        fail(source, "malformed TOML at line " + std::to_string(where.line) + ", column " +
                         std::to_string(where.column) + " (" + quoted_line(toml_text, where.line) +
                         "): " + std::string(error.description()));
    }
    StatedConfig out;
    RunConfig& config = out.config;
    std::vector<const KeySpec*> stated;
    for (const auto& [section_key, section_node] : root) {
        const std::string section(section_key.str());
        const toml::table* table = section_node.as_table();
        bool known_section = false;
        for (const auto& spec : specs()) known_section = known_section || section == spec.section;
        if (!known_section || table == nullptr)
            fail(source, "unknown section or key '" + section + "'; sections are [system], [dynamics], [run], [sample], [scene]");
        for (const auto& [key, node] : *table) {
            const KeySpec* found = nullptr;
            for (const auto& spec : specs())
                if (section == spec.section && key.str() == spec.name) found = &spec;
            if (found == nullptr) {
                std::string known;
                for (const auto& spec : specs())
                    if (section == spec.section) known += (known.empty() ? "" : ", ") + std::string(spec.name);
                fail(source, "unknown key [" + section + "] " + std::string(key.str()) + "; keys of [" +
                                 section + "] are " + known);
            }
            read_key(config, *found, node, source);
            stated.push_back(found);
        }
    }
    for (const KeySpec* spec : stated) out.stated.push_back(spec->name);
    if (config.camera_frames == 0)
        for (const KeySpec* spec : stated)
            if (spec->camera_only && std::string(spec->name) != "camera_frames")
                fail(source, key_name(*spec) + " is read only with [sample] camera_frames > 0 (the camera is off)");
    if (config.geometry != "channel")
        for (const KeySpec* spec : stated)
            if (spec->channel_only && std::string(spec->name) != "geometry")
                fail(source, key_name(*spec) + " is read only with [scene] geometry = \"channel\"");
    if (config.start != "file")
        for (const KeySpec* spec : stated)
            if (spec->file_start_only)
                fail(source, key_name(*spec) + " is read only with [system] start = \"file\" (start is \"" +
                                 config.start + "\")");
    return out;
}

std::string config_text(const RunConfig& config) {
    std::string out;
    std::string section;
    for (const auto& spec : specs()) {
        if (spec.file_start_only && config.start != "file") continue;
        if (spec.camera_only && config.camera_frames == 0) continue;  // configs without the camera read as before it
        if (spec.channel_only && config.geometry != "channel") continue;  // and periodic ones as before the channel
        if (section != spec.section) {
            section = spec.section;
            out += (out.empty() ? "" : "\n") + std::string("[") + section + "]\n";
        }
        out += std::string(spec.name) + " = " + value_text(config, spec) + "\n";
    }
    return out;
}

const std::vector<KeyDoc>& config_keys() {
    static const std::vector<KeyDoc> docs = [] {
        std::vector<KeyDoc> out;
        const RunConfig defaults;
        for (const auto& spec : specs())
            out.push_back({spec.section, spec.name, spec.unit, value_text(defaults, spec), format_range(spec),
                           spec.meaning, spec.file_start_only, spec.camera_only, spec.channel_only});
        return out;
    }();
    return docs;
}

}  // namespace edmd
