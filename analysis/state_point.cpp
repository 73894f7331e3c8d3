#include "state_point.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <optional>

#include "input_error.hpp"
#include "table.hpp"

namespace analysis {

namespace {

// The value of [section] key, or InputError naming it when it is absent or not a number.
template <typename T>
T required_key(const toml::table& config, const char* section, const char* key, const std::string& path) {
    const std::optional<T> value = config[section][key].value<T>();
    if (!value)
        throw InputError(path + ": /parameters/config has no numeric [" + std::string(section) + "] " + key +
                         " (not a config written by edsim)");
    return *value;
}

toml::table parse_config_text(const std::string& config_text, const std::string& path) {
    try {
        return toml::parse(config_text);
    } catch (const toml::parse_error& e) {
        throw InputError(path + ": /parameters/config is not valid TOML: " + std::string(e.description()));
    }
}

// The text of [section] key, or InputError naming it.
std::string required_text(const toml::table& config, const char* section, const char* key, const std::string& path) {
    const std::optional<std::string> value = config[section][key].value<std::string>();
    if (!value)
        throw InputError(path + ": /parameters/config has no text [" + std::string(section) + "] " + key +
                         " (not a config written by edsim)");
    return *value;
}

}  // namespace

RunProtocol parse_run_protocol(const std::string& config_text, const std::string& path) {
    const toml::table config = parse_config_text(config_text, path);
    RunProtocol p;
    p.start = required_text(config, "system", "start", path);
    p.correlator = required_text(config, "sample", "correlator", path);
    p.equilibration = required_key<double>(config, "run", "equilibration", path);
    p.production = required_key<double>(config, "run", "production", path);
    p.blocks = required_key<std::int64_t>(config, "run", "blocks", path);
    p.interval = required_key<double>(config, "sample", "interval", path);
    p.thermo_interval = required_key<double>(config, "sample", "thermo_interval", path);
    p.snapshot_interval = required_key<double>(config, "sample", "snapshot_interval", path);
    return p;
}

StatePoint parse_state_point(const std::string& config_text, const std::string& path) {
    const toml::table config = parse_config_text(config_text, path);
    StatePoint s;
    s.particles = required_key<std::int64_t>(config, "system", "particles", path);
    s.packing_fraction = required_key<double>(config, "system", "packing_fraction", path);
    s.temperature = required_key<double>(config, "system", "temperature", path);
    s.restitution = required_key<double>(config, "dynamics", "restitution", path);
    s.shear_rate = required_key<double>(config, "dynamics", "shear_rate", path);
    s.tc_time = required_key<double>(config, "dynamics", "tc_time", path);
    s.seed = required_key<std::int64_t>(config, "run", "seed", path);
    if (s.particles < 1) throw InputError(path + ": /parameters/config has particles = " + std::to_string(s.particles));
    if (!(s.packing_fraction > 0.0 && s.packing_fraction < 1.0))
        throw InputError(path + ": /parameters/config has packing_fraction = " + format_number(s.packing_fraction));
    if (!(s.temperature > 0.0) || !std::isfinite(s.temperature))
        throw InputError(path + ": /parameters/config has temperature = " + format_number(s.temperature));
    return s;
}

std::string state_point_difference(const StatePoint& a, const StatePoint& b) {
    auto differ = [](const char* name, double x, double y) {
        return x == y ? std::string() : std::string(name) + " " + format_number(x) + " against " + format_number(y);
    };
    for (const std::string& d :
         {differ("particles", static_cast<double>(a.particles), static_cast<double>(b.particles)),
          differ("packing_fraction", a.packing_fraction, b.packing_fraction),
          differ("restitution", a.restitution, b.restitution), differ("shear_rate", a.shear_rate, b.shear_rate),
          differ("tc_time", a.tc_time, b.tc_time), differ("temperature", a.temperature, b.temperature)})
        if (!d.empty()) return d;
    return {};
}

}  // namespace analysis
