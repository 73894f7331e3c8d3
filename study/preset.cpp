// edpreset's expansion: a study preset (study/presets/<name>.toml) becomes one edsim config per run
// and a make fragment that tells the Makefile which runs exist and what each figure draws.
//
// A preset is TOML: `[defaults]` holds config sections shared by every run, `[runs.<name>]` the
// settings in which a run differs, `[figures.<name>]` each figure's script, sets and tables,
// `[fits]` the windows of the fits of psi's tail (a run with `replicas = K` stands for K seeds
// pooled under its name, see SetOptions), `[sweeps]` grids of runs, `report = false` for a preset
// whose results another preset's report shows, `shows`, `shows_first_built` and `shows_if_built`
// the presets whose results this one's report shows, `[tracks.<name>]` the experiment's analysis
// (edstat track) of a channel set's camera, and `base` optionally names a preset (relative to this one) that
// this one is laid over, key by key. A run's config is the defaults with the run's settings laid
// over them. Everything is checked before anything is written; every string that reaches the
// make fragment is held to a safe alphabet (make_fragment.hpp).
#include "preset.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "make_fragment.hpp"
#include "output_file.hpp"
#include "preset_error.hpp"

namespace preset {

namespace {

namespace fs = std::filesystem;

// One run before its config is made: its name, its settings, and where it came from ("[runs]" or
// "sweep NAME"), for the message about a run defined twice.
struct ListedRun {
    std::string name;
    toml::table settings;
    std::string source;
    std::string set;  // the state point's name: the run's own, or that of the run it replicates
};

// How a run of [runs] is pooled: `replicas = K` makes it K runs <name>-r<k> (k = 1 .. K, zero
// padded to K's width) of seeds seed·1000 + k, whose tables are pooled under <name>;
// `fluid_only = true` pools only what each run saw before it crystallised; `jackknife = "runs"`
// takes errors across the runs (replicas) instead of across blocks.
struct SetOptions {
    int replicas = 0;  // 0: the run stands for itself
    bool fluid_only = false, jackknife_runs = false;
};

// Takes the pooling keys out of a run's settings (what is left are config sections).
SetOptions take_set_options(toml::table& settings, const std::string& where) {
    SetOptions o;
    if (settings.contains("replicas")) {
        const auto k = settings["replicas"].value<std::int64_t>();
        if (!settings["replicas"].is_integer() || !k || *k < 2 || *k > 999)
            throw PresetError(where + ".replicas must be a whole number in 2 .. 999 (independent seeds of the run)");
        o.replicas = static_cast<int>(*k);
    }
    if (settings.contains("fluid_only")) {
        if (!settings["fluid_only"].is_boolean()) throw PresetError(where + ".fluid_only must be true or false");
        o.fluid_only = settings["fluid_only"].value_or(false);
    }
    if (settings.contains("jackknife")) {
        const auto mode = settings["jackknife"].value<std::string>();
        if (!mode || (*mode != "blocks" && *mode != "runs"))
            throw PresetError(where + ".jackknife must be \"blocks\" or \"runs\" (what the error jackknife leaves out)");
        o.jackknife_runs = *mode == "runs";
    }
    for (const char* key : {"replicas", "fluid_only", "jackknife"}) settings.erase(key);
    return o;
}

// The runs of a run with replicas: its settings, each with the replica's seed and name.
std::vector<ListedRun> replicate(const std::string& run, const toml::table& settings, int replicas,
                                 const toml::table* defaults, const std::string& where) {
    const auto own = settings["run"]["seed"].value<std::int64_t>();
    const auto seed = own ? own : defaults ? (*defaults)["run"]["seed"].value<std::int64_t>() : std::nullopt;
    constexpr std::int64_t largest_seed = 4294967295;  // edsim's run.seed range
    if (!seed || *seed < 0 || *seed * 1000 + replicas > largest_seed)
        throw PresetError(where + ".replicas needs run.seed, a whole number in 0 .. " +
                          std::to_string((largest_seed - replicas) / 1000) + " (replica k gets seed * 1000 + k)");
    const int width = static_cast<int>(std::to_string(replicas).size());
    std::vector<ListedRun> out;
    for (int k = 1; k <= replicas; ++k) {
        std::string number = std::to_string(k);
        number.insert(0, static_cast<std::size_t>(width) - number.size(), '0');
        toml::table replica = settings;
        if (!replica["run"].is_table()) replica.insert_or_assign("run", toml::table{});
        replica["run"].as_table()->insert_or_assign("seed", *seed * 1000 + k);
        out.push_back({run + "-r" + number, std::move(replica), "replica " + number + " of [runs] " + run, run});
    }
    return out;
}

// Lays `over` onto `base`: tables merge key by key, any other value replaces.
void overlay(toml::table& base, const toml::table& over) {
    for (const auto& [key, value] : over) {
        if (value.is_table() && base[key].is_table())
            overlay(*base[key].as_table(), *value.as_table());
        else
            base.insert_or_assign(key, value);
    }
}

// A config section or key name as edsim's config reads it: a bare TOML key. Anything else (a
// quoted key holding '=', '.', a line break) would change what the config says.
void check_config_key(const std::string& where, const std::string& key) {
    const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    if (!bare)
        throw PresetError(where + ": config key '" + printable(key) +
                          "' is refused: it may hold only letters, digits, '_' and '-'");
}

// One scalar in TOML: floats in their shortest round-trip form (0.2, not 0.20000000000000001),
// always with a '.' or an exponent so that they stay floats.
std::string scalar_text(const toml::node& value, const std::string& key) {
    if (const auto* f = value.as_floating_point()) {
        char buffer[64];
        const auto end = std::to_chars(buffer, buffer + sizeof buffer, f->get()).ptr;
        std::string text(buffer, end);
        if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
        return text;
    }
    if (value.is_integer() || value.is_string() || value.is_boolean()) {
        std::ostringstream text;
        text << toml::toml_formatter(value, toml::format_flags::none);
        return text.str();
    }
    throw PresetError(key + " must be a number, a string or a boolean");
}

// A value as it appears in a run's name: strings bare, whole numbers of floating type in fixed
// notation (2e5 -> 200000.0, whose name needs no '+'), anything else as in the config.
std::string name_text(const toml::node& value, const std::string& key) {
    if (const auto text = value.value<std::string>()) return *text;
    if (const auto* f = value.as_floating_point(); f && std::abs(f->get()) < 1e15 && f->get() == std::floor(f->get())) {
        char buffer[64];
        const auto end = std::to_chars(buffer, buffer + sizeof buffer, f->get(), std::chars_format::fixed).ptr;
        return std::string(buffer, end) + ".0";
    }
    return scalar_text(value, key);
}

// The config as edsim reads it: `[section]` headers in name order, `key = value` lines in name
// order. One spelling for one config, whatever inline tables or dotted keys the preset used.
std::string config_text(const toml::table& config, const std::string& where) {
    std::ostringstream text;
    for (const auto& [section, body] : config) {
        const std::string name(section.str());
        check_config_key(where, name);
        if (!body.is_table()) throw PresetError(where + ": '" + name + "' must be a config section such as [system]");
        text << "\n[" << name << "]\n";
        for (const auto& [key, value] : *body.as_table()) {
            const std::string here = where + ": " + name + "." + std::string(key.str());
            check_config_key(here, std::string(key.str()));
            text << key.str() << " = " << scalar_text(value, here) << "\n";
        }
    }
    return text.str();
}

// Refuses any key of `table` not in `allowed`, naming it and the allowed ones.
void check_keys(const toml::table& table, const std::vector<std::string>& allowed, const std::string& where) {
    for (const auto& [key, value] : table) {
        if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
        std::string list;
        for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
        throw PresetError(where + ": unknown key '" + printable(std::string(key.str())) + "' (allowed: " + list + ")");
    }
}

// One grid of a sweep: every combination of the values of `vary` (label -> {key = "section.name",
// values}) laid over `settings`, in label order; each run is named <sweep>-<label><value>-...
std::vector<std::pair<std::string, toml::table>> expand_grid(const std::string& sweep, const toml::table& vary,
                                                             const toml::table& settings, const std::string& where,
                                                             const std::string& file) {
    if (vary.empty()) throw PresetError(where + " must name at least one key to vary");
    std::vector<std::pair<std::string, toml::table>> runs{{sweep, settings}};
    for (const auto& [label, spec] : vary) {
        const std::string here = where + "." + std::string(label.str());
        require_name_chars(file, here, "sweep label", std::string(label.str()));
        if (spec.as_table()) check_keys(*spec.as_table(), {"key", "values"}, here);
        const auto key = spec.as_table() ? (*spec.as_table())["key"].value<std::string>() : std::nullopt;
        const toml::array* values = spec.as_table() ? (*spec.as_table())["values"].as_array() : nullptr;
        const auto dot = key ? key->find('.') : std::string::npos;
        if (!key || dot == std::string::npos || !values || values->empty())
            throw PresetError(here + " must be {key = \"section.name\", values = [...]}");
        std::vector<std::pair<std::string, toml::table>> grown;
        for (const auto& [run, base] : runs)
            for (const auto& v : *values) {
                const std::string value_name = name_text(v, here);
                require_name_chars(file, here + ".values", "value (it becomes part of a run name)", value_name);
                toml::table next = base;
                if (!next[key->substr(0, dot)].is_table()) next.insert_or_assign(key->substr(0, dot), toml::table{});
                next[key->substr(0, dot)].as_table()->insert_or_assign(key->substr(dot + 1), v);
                grown.emplace_back(run + "-" + std::string(label.str()) + value_name, std::move(next));
            }
        runs = std::move(grown);
    }
    return runs;
}

// A sweep: one grid (`vary` a table, see expand_grid) or the union of several (`vary` an array of
// such tables, for a ladder whose arms reach further than a full grid could afford), laid over
// `settings`. With `outcomes = true` a run's failure (collapse, overlap) is a result, not an error;
// with `ladder = true` the runs make up one cost-error ladder.
std::vector<std::pair<std::string, toml::table>> expand_sweep(const std::string& sweep, const toml::node& node,
                                                              const std::string& preset) {
    const std::string where = preset + ": sweeps." + sweep;
    const toml::table* table = node.as_table();
    if (!table) throw PresetError(where + " must be a table with settings, vary, outcomes and ladder");
    check_keys(*table, {"settings", "vary", "outcomes", "ladder"}, where);
    for (const char* flag : {"outcomes", "ladder"})
        if (table->contains(flag) && !(*table)[flag].is_boolean())
            throw PresetError(where + "." + flag + " must be true or false");
    if (table->contains("settings") && !(*table)["settings"].is_table())
        throw PresetError(where + ".settings must be a table of config sections");
    const toml::table no_settings;
    const toml::table* settings = (*table)["settings"].as_table();
    std::vector<const toml::table*> grids;
    if (const toml::array* list = (*table)["vary"].as_array()) {
        for (const auto& grid : *list) grids.push_back(grid.as_table());
    } else {
        grids.push_back((*table)["vary"].as_table());
    }
    if (grids.empty() || std::find(grids.begin(), grids.end(), nullptr) != grids.end())
        throw PresetError(where + ".vary must be a table of keys to vary, or a list of such tables");
    std::vector<std::pair<std::string, toml::table>> runs;
    for (std::size_t g = 0; g < grids.size(); ++g) {
        std::string here = where + ".vary";
        if (grids.size() > 1) here.append("[").append(std::to_string(g)).append("]");
        for (auto& run : expand_grid(sweep, *grids[g], settings ? *settings : no_settings, here, preset)) {
            for (const auto& earlier : runs)
                if (earlier.first == run.first) throw PresetError(here + " repeats run " + run.first);
            runs.push_back(std::move(run));
        }
    }
    return runs;
}

// Refuses a preset file that is missing, a directory, a device node or unreadable, naming who
// asked for it (the command line, or the preset whose `base` names it).
void check_preset_file(const fs::path& path, const std::string& named_by) {
    std::error_code error;
    if (!fs::exists(path, error)) throw PresetError(path.string() + ": no such preset file" + named_by);
    try {
        common::check_input_file(path.string(), "preset");
    } catch (const common::BadPath& e) {
        throw PresetError(e.what() + named_by);
    }
}

toml::table parse(const fs::path& path) {
    try {
        return toml::parse_file(path.string());
    } catch (const toml::parse_error& e) {
        std::ostringstream where;
        where << e.source().begin;
        throw PresetError(path.string() + ":" + where.str() + ": " + std::string(e.description()));
    }
}

// The top-level keys of a preset file, each of the TOML type it must have.
void check_preset_keys(const toml::table& doc, const std::string& file) {
    check_keys(doc, {"base", "description", "report", "shows", "shows_first_built", "shows_if_built", "defaults", "runs",
                     "sweeps", "figures", "fits", "tracks"},
               file);
    if (doc.contains("base") && !doc["base"].is_string()) throw PresetError(file + ": base must be a file name");
    if (doc.contains("description") && !doc["description"].is_string())
        throw PresetError(file + ": description must be a string");
    if (doc.contains("report") && !doc["report"].is_boolean())
        throw PresetError(file + ": report must be true or false (whether the preset makes its own report)");
    for (const char* section : {"defaults", "runs", "sweeps", "figures", "fits", "tracks"})
        if (doc.contains(section) && !doc[section].is_table())
            throw PresetError(file + ": " + section + " must be a table ([" + section + "])");
}

// Reads a preset and, recursively, the presets it is based on; `sources` collects every file read.
toml::table load(const fs::path& path, std::vector<std::string>& sources, const std::string& named_by) {
    if (sources.size() > 8) throw PresetError(path.string() + ": presets based on each other in a loop");
    check_preset_file(path, named_by);
    sources.push_back(path.string());
    toml::table doc = parse(path);
    check_preset_keys(doc, path.string());
    const auto base = doc["base"].value<std::string>();
    if (!base) return doc;
    require_safe_relative_path(path.string(), "base", *base);
    toml::table merged = load(path.parent_path() / *base, sources, " (named by base in " + path.string() + ")");
    doc.erase("base");
    overlay(merged, doc);
    return merged;
}

// Adds a run to the list of every run ([runs] first, then the sweeps), refusing a name already
// listed and naming both of its sources (a sweep's own repeats are refused by expand_sweep).
void add_run(std::vector<ListedRun>& listed, ListedRun run, const std::string& preset) {
    for (const ListedRun& earlier : listed)
        if (earlier.name == run.name)
            throw PresetError(preset + ": run " + run.name + " comes from " + earlier.source + " and from " +
                              run.source + "; every run needs a name of its own");
    listed.push_back(std::move(run));
}

// The runs of [runs] (a run with replicas as its replicas), and the sets pooled fluid-only or
// with errors across runs.
struct RunLists {
    std::vector<ListedRun> listed;
    std::vector<std::string> fluid_only, jackknife_runs;
};

RunLists list_runs(const toml::table* runs, const toml::table* defaults, const std::string& preset) {
    RunLists lists;
    if (!runs) return lists;
    for (const auto& [key, value] : *runs) {
        const std::string run(key.str()), where = preset + ": runs." + run;
        require_safe_name(preset, "runs", "run name", run);
        if (!value.is_table()) throw PresetError(where + " must be a table of config sections");
        toml::table settings = *value.as_table();
        const SetOptions options = take_set_options(settings, where);
        if (options.fluid_only) lists.fluid_only.push_back(run);
        if (options.jackknife_runs) lists.jackknife_runs.push_back(run);
        if (options.replicas == 0) add_run(lists.listed, {run, settings, "[runs]", run}, preset);
        else
            for (ListedRun& replica : replicate(run, settings, options.replicas, defaults, where))
                add_run(lists.listed, std::move(replica), preset);
    }
    return lists;
}

// The parts of the make fragment and the ladder list that the sweeps add.
struct SweepLists {
    std::vector<std::string> outcome_runs, ladder_runs;
    std::map<std::string, std::vector<std::string>> members;  // sweep -> its runs
    std::string ladders;  // run <tab> ladder (its sweep), for the cost-error table
};

SweepLists list_sweeps(const toml::table* sweeps, std::vector<ListedRun>& listed, const std::string& preset) {
    SweepLists lists;
    if (!sweeps) return lists;
    for (const auto& [key, value] : *sweeps) {
        const std::string sweep(key.str());
        require_safe_name(preset, "sweeps", "sweep name", sweep);
        const auto members = expand_sweep(sweep, value, preset);
        const bool outcomes = (*value.as_table())["outcomes"].value_or(false);
        const bool ladder = (*value.as_table())["ladder"].value_or(false);
        for (const auto& [run, settings] : members) {
            require_safe_name(preset, "sweeps." + sweep, "run name", run);
            lists.members[sweep].push_back(run);
            if (outcomes) lists.outcome_runs.push_back(run);
            if (ladder) {
                lists.ladder_runs.push_back(run);
                lists.ladders += run + "\t" + sweep + "\n";
            }
            add_run(listed, {run, settings, "sweep " + sweep, run}, preset);
        }
    }
    return lists;
}

// A list of safe names at `where` (a figure's sets or tables, the presets a report shows); none
// when the key is absent.
std::vector<std::string> name_list(const toml::node* node, const std::string& preset, const std::string& where,
                                   const std::string& what) {
    if (!node) return {};
    const toml::array* list = node->as_array();
    if (!list) throw PresetError(preset + ": " + where + " must be a list of " + what + "s");
    std::vector<std::string> names;
    for (const auto& item : *list) {
        const auto name = item.value<std::string>();
        if (!name) throw PresetError(preset + ": " + where + " must be a list of " + what + "s (strings)");
        require_safe_name(preset, where, what, *name);
        names.push_back(*name);
    }
    return names;
}

// The experiment's analyses ([tracks.<name>]): edstat track on the camera of one channel set, with
// its options; each writes the folder tables/track-<name>/ (layers, profile, density, and
// psi-layer-K, msd-layer-K for each of its layers). Returns each track's layer count.
std::map<std::string, int> add_tracks(MakeFragment& mk, const toml::table* tracks, const std::vector<std::string>& channel_sets,
                                      const std::string& preset) {
    // Option keys and their edstat track flags; `set` names the channel set.
    const std::vector<std::pair<std::string, std::string>> options = {
        {"wall", "--wall"},       {"direction", "--direction"}, {"layers", "--layers"},
        {"layer_width", "--layer-width"}, {"travel", "--travel"}, {"max_lag", "--max-lag"},
        {"blocks", "--blocks"},   {"q6_every", "--q6-every"},   {"velocity_frames", "--velocity-frames"},
        {"noise", "--noise"},     {"noise_seed", "--noise-seed"}};
    std::map<std::string, int> layers_of;
    std::vector<std::string> names;
    if (!tracks) {
        mk.assign("PRESET_TRACKS", names);
        return layers_of;
    }
    for (const auto& [key, value] : *tracks) {
        const std::string name(key.str());
        require_safe_name(preset, "tracks", "track name", name);
        const std::string where = preset + ": tracks." + name;
        const toml::table* entry = value.as_table();
        if (!entry) throw PresetError(where + " must be a table: set and the options of edstat track");
        const auto set = (*entry)["set"].value<std::string>();
        if (!set || std::find(channel_sets.begin(), channel_sets.end(), *set) == channel_sets.end())
            throw PresetError(where + ".set must name a set of [scene] geometry = \"channel\" runs (" +
                              (channel_sets.empty() ? std::string("the preset has none") : "one of: " + [&] {
                                  std::string all;
                                  for (const auto& c : channel_sets) all += (all.empty() ? "" : ", ") + c;
                                  return all;
                              }()) + ")");
        std::vector<std::string> flags;
        int layers = 5;  // edstat track's default
        for (const auto& [field, option] : *entry) {
            const std::string f(field.str());
            if (f == "set") continue;
            const auto known = std::find_if(options.begin(), options.end(), [&](const auto& o) { return o.first == f; });
            if (known == options.end()) {
                std::string allowed = "set";
                for (const auto& o : options) allowed += ", " + o.first;
                throw PresetError(where + "." + printable(f) + " is not a track setting (allowed: " + allowed + ")");
            }
            if (!option.is_number()) throw PresetError(where + "." + f + " must be a number");
            flags.push_back(known->second);
            flags.push_back(scalar_text(option, where + "." + f));
            if (f == "layers") {
                const auto count = option.value<std::int64_t>();
                if (!count || *count < 1 || *count > 1000) throw PresetError(where + ".layers must be a whole number in 1 .. 1000");
                layers = static_cast<int>(*count);
            }
        }
        std::vector<std::string> layer_numbers;
        for (int k = 0; k < layers; ++k) layer_numbers.push_back(std::to_string(k));
        mk.assign("PRESET_TRACK_SET_" + name, *set);
        mk.assign("PRESET_TRACK_FLAGS_" + name, flags);
        mk.assign("PRESET_TRACK_LAYERS_" + name, layer_numbers);
        layers_of[name] = layers;
        names.push_back(name);
    }
    mk.assign("PRESET_TRACKS", names);
    return layers_of;
}

// The tables the Makefile makes for every set (tables/<kind>-<set>.tsv; fit-exp and fit-power for
// sheared sets, fit-tail for the others).
const std::vector<std::string> per_set_tables = {"vacf", "msd", "q6", "fit-exp", "fit-power", "fit-tail"};

// The figures' lines of the make fragment; returns the figure names.
// [figures.<name>]: the gnuplot script (figures/<script>.gp, the figure's name unless given), the
// sets it draws, and the tables it is handed, in this order: each of `preset_tables` once
// (tables/<t>.tsv), then each kind of `tables` for every set (tables/<kind>-<set>.tsv, all sets of
// one kind before the next kind). So a new figure is a script and a preset entry.
std::vector<std::string> add_figures(MakeFragment& mk, const toml::table* figures,
                                     const std::vector<std::string>& run_names, const std::map<std::string, int>& tracks,
                                     const std::string& preset) {
    std::vector<std::string> figure_names;
    if (!figures) return figure_names;
    for (const auto& [key, value] : *figures) {
        const std::string figure(key.str());
        require_safe_name(preset, "figures", "figure name", figure);
        const std::string where = "figures." + figure;
        const toml::table* entry = value.as_table();
        if (!entry)
            throw PresetError(preset + ": " + where + " must be a table: script, sets, tables, preset_tables");
        for (const auto& [field, _] : *entry)
            if (field != "script" && field != "sets" && field != "tables" && field != "preset_tables" &&
                field != "tracks" && field != "track_tables")
                throw PresetError(preset + ": " + where + "." + printable(std::string(field.str())) +
                                  " is not a figure setting (allowed: script, sets, tables, preset_tables, tracks, track_tables)");
        const std::vector<std::string> sets = name_list(entry->get("sets"), preset, where + ".sets", "set name");
        for (const std::string& set : sets)
            if (std::find(run_names.begin(), run_names.end(), set) == run_names.end())
                throw PresetError(preset + ": " + where + ".sets names a set that [runs] and [sweeps] do not define ('" +
                                  set + "')");
        const std::vector<std::string> kinds = name_list(entry->get("tables"), preset, where + ".tables", "table kind");
        for (const std::string& kind : kinds)
            if (std::find(per_set_tables.begin(), per_set_tables.end(), kind) == per_set_tables.end())
                throw PresetError(preset + ": " + where + ".tables names '" + kind +
                                  "', which is no table of a set (vacf, msd, q6, fit-exp, fit-power, fit-tail)");
        const std::vector<std::string> whole = name_list(entry->get("preset_tables"), preset, where + ".preset_tables", "table name");
        // The experiment's tables: each of track_tables for every one of tracks (tables/track-<t>/<kind>.tsv).
        const std::vector<std::string> figure_tracks = name_list(entry->get("tracks"), preset, where + ".tracks", "track name");
        const std::vector<std::string> track_kinds =
            name_list(entry->get("track_tables"), preset, where + ".track_tables", "track table");
        for (const std::string& t : figure_tracks) {
            const auto found = tracks.find(t);
            if (found == tracks.end())
                throw PresetError(preset + ": " + where + ".tracks names a track that [tracks] does not define ('" + t + "')");
            for (const std::string& kind : track_kinds) {
                bool known = kind == "layers" || kind == "profile" || kind == "density";
                for (int k = 0; k < found->second; ++k)
                    known = known || kind == "psi-layer-" + std::to_string(k) || kind == "msd-layer-" + std::to_string(k);
                if (!known)
                    throw PresetError(preset + ": " + where + ".track_tables names '" + kind + "', which track " + t +
                                      " does not write (layers, profile, density, psi-layer-K, msd-layer-K for K < " +
                                      std::to_string(found->second) + ")");
            }
        }
        if (figure_tracks.empty() != track_kinds.empty())
            throw PresetError(preset + ": " + where + " needs both tracks and track_tables, or neither");
        if (kinds.empty() && whole.empty() && track_kinds.empty())
            throw PresetError(preset + ": " + where + " names no table (tables = [\"vacf\", ...] per set, or preset_tables)");
        if (!kinds.empty() && sets.empty())
            throw PresetError(preset + ": " + where + ".tables are per set, and " + where + ".sets is empty");
        std::string script = figure;
        if (entry->contains("script")) {
            const auto given = (*entry)["script"].value<std::string>();
            if (!given) throw PresetError(preset + ": " + where + ".script must be the name of a script in figures/");
            require_safe_name(preset, where + ".script", "script name", *given);
            script = *given;
        }
        mk.assign("PRESET_FIGURE_" + figure, sets);
        mk.assign("PRESET_FIGURE_SCRIPT_" + figure, script);
        mk.assign("PRESET_FIGURE_TABLES_" + figure, kinds);
        mk.assign("PRESET_FIGURE_PRESET_TABLES_" + figure, whole);
        mk.assign("PRESET_FIGURE_TRACKS_" + figure, figure_tracks);
        mk.assign("PRESET_FIGURE_TRACK_TABLES_" + figure, track_kinds);
        figure_names.push_back(figure);
    }
    return figure_names;
}

// A window [t1, t2] of the elastic |psi|'s tail (in tau) from `where`, as make's t1:t2.
std::pair<std::string, std::string> tail_window(const toml::node* node, const std::string& where) {
    const toml::array* tail = node ? node->as_array() : nullptr;
    const auto t1 = tail && tail->size() == 2 ? (*tail)[0].value<double>() : std::nullopt;
    const auto t2 = tail && tail->size() == 2 ? (*tail)[1].value<double>() : std::nullopt;
    if (!t1 || !t2 || !(*t1 > 0 && *t2 > *t1 && std::isfinite(*t2)))
        throw PresetError(where + " must be [t1, t2] with 0 < t1 < t2 (in tau)");
    return {scalar_text(toml::value<double>(*t1), "t1"), scalar_text(toml::value<double>(*t2), "t2")};
}

// The fit windows: the tail of the elastic |psi| (t in tau), for every set or, in
// elastic_tail_by_set, for one (a box-limited window depends on N), and where the sheared psi's
// tail begins.
void add_fits(MakeFragment& mk, const toml::table* fits, const std::vector<std::string>& set_names,
              const std::string& preset) {
    const toml::table no_fits;
    for (const auto& [key, value] : fits ? *fits : no_fits)
        if (key != "elastic_tail" && key != "elastic_tail_by_set" && key != "sheared_tail_below")
            throw PresetError(preset + ": fits." + printable(std::string(key.str())) +
                              " is not a fit setting (allowed: elastic_tail, elastic_tail_by_set, sheared_tail_below)");
    const auto [t1, t2] = tail_window(fits ? (*fits)["elastic_tail"].node() : nullptr, preset + ": fits.elastic_tail");
    mk.assign_range("PRESET_ELASTIC_TAIL", t1, t2);
    const toml::node* by_set = fits ? (*fits)["elastic_tail_by_set"].node() : nullptr;
    if (by_set && !by_set->is_table())
        throw PresetError(preset + ": fits.elastic_tail_by_set must be a table of set = [t1, t2]");
    if (by_set)
        for (const auto& [key, value] : *by_set->as_table()) {
            const std::string set(key.str());
            const std::string where = preset + ": fits.elastic_tail_by_set." + printable(set);
            if (std::find(set_names.begin(), set_names.end(), set) == set_names.end())
                throw PresetError(where + " names a set that [runs] and [sweeps] do not define");
            const auto [low, high] = tail_window(&value, where);
            mk.assign_range("PRESET_ELASTIC_TAIL_" + set, low, high);
        }
    const auto below = fits ? (*fits)["sheared_tail_below"].value<double>() : std::nullopt;
    if (!below || !(*below > 0 && *below < 1))
        throw PresetError(preset + ": fits.sheared_tail_below must be a number in (0, 1)");
    mk.assign("PRESET_SHEARED_TAIL_BELOW", scalar_text(toml::value<double>(*below), "below"));
}

}  // namespace

std::vector<OutputFile> expand_preset(const fs::path& preset_path) {
    const std::string preset = preset_path.string();
    require_safe_path(preset, "the preset's path", "path (it goes into the make fragment)", preset);
    const std::string name = preset_path.stem().string();
    std::vector<std::string> sources;
    const toml::table doc = load(preset_path, sources, "");
    const toml::table empty;
    const toml::table* defaults = doc["defaults"].as_table();
    const toml::table* runs = doc["runs"].as_table();
    if ((!runs || runs->empty()) && !doc["sweeps"].is_table())
        throw PresetError(preset + ": [runs] or [sweeps] must list at least one run");

    RunLists lists = list_runs(runs, defaults, preset);
    std::vector<ListedRun>& listed = lists.listed;
    const SweepLists sweeps = list_sweeps(doc["sweeps"].as_table(), listed, preset);

    std::vector<OutputFile> files;
    std::vector<std::string> run_names, set_names, sheared, channel;
    std::map<std::string, std::vector<std::string>> members;  // set -> its replicas
    std::string set_list;
    for (const ListedRun& run : listed) {
        toml::table config = defaults ? *defaults : empty;
        overlay(config, run.settings);
        files.push_back({fs::path("configs") / (run.name + ".toml"),
                         "# run " + run.name + " of preset " + name +
                             ", written by edpreset; edit the preset, not this file\n" +
                             config_text(config, preset + ": runs." + run.name)});
        run_names.push_back(run.name);
        set_list += run.name + "\t" + run.set + "\n";
        if (run.set != run.name) members[run.set].push_back(run.name);
        if (!set_names.empty() && set_names.back() == run.set) continue;
        if (std::find(set_names.begin(), set_names.end(), run.set) != set_names.end())
            throw PresetError(preset + ": " + run.set + " names both a run and the replicas of [runs] " + run.set +
                              "; their tables would be one file");
        set_names.push_back(run.set);
        if (config["dynamics"]["shear_rate"].value_or(0.0) > 0.0) sheared.push_back(run.set);
        if (config["scene"]["geometry"].value_or(std::string("periodic")) == "channel") channel.push_back(run.set);
    }

    MakeFragment mk;
    mk.comment("Generated from " + preset + " by edpreset; edit the preset, not this file.");
    mk.assign("PRESET_SOURCES", sources);
    mk.assign("PRESET_RUNS", run_names);
    mk.assign("PRESET_SETS", set_names);
    for (const auto& [set, runs_of_set] : members) mk.assign("PRESET_MEMBERS_" + set, runs_of_set);
    mk.assign("PRESET_FLUID_ONLY", lists.fluid_only);
    mk.assign("PRESET_JACKKNIFE_RUNS", lists.jackknife_runs);
    mk.assign("PRESET_SHEARED", sheared);
    mk.assign("PRESET_CHANNEL", channel);
    mk.assign("PRESET_OUTCOME_RUNS", sweeps.outcome_runs);
    mk.assign("PRESET_LADDER_RUNS", sweeps.ladder_runs);
    mk.assign("PRESET_REPORT", doc["report"].value_or(true) ? "yes" : "");
    // The presets whose results this one's report shows: `make all` builds them alongside.
    mk.assign("PRESET_SHOWS", name_list(doc.get("shows"), preset, "shows", "preset name"));
    // Presets shown if built, the first that is (tails-cluster before tails: the largest N).
    mk.assign("PRESET_SHOWS_FIRST_BUILT",
              name_list(doc.get("shows_first_built"), preset, "shows_first_built", "preset name"));
    for (const auto& [sweep, sweep_members] : sweeps.members) mk.assign("PRESET_SWEEP_" + sweep, sweep_members);
    // Presets shown each when built (the experiment's, whose runs take longer than make all's budget).
    mk.assign("PRESET_SHOWS_IF_BUILT", name_list(doc.get("shows_if_built"), preset, "shows_if_built", "preset name"));
    const std::map<std::string, int> tracks = add_tracks(mk, doc["tracks"].as_table(), channel, preset);
    mk.assign("PRESET_FIGURES", add_figures(mk, doc["figures"].as_table(), set_names, tracks, preset));
    // A preset of channels alone fits no psi tail: [fits] may be left out.
    if (doc["fits"].is_table() || channel.size() < set_names.size()) add_fits(mk, doc["fits"].as_table(), set_names, preset);

    files.push_back({"sets.tsv", "# the runs of preset " + name +
                                     " and the state point (set of replicas) each is pooled into, written by edpreset: run, set\n" +
                                     set_list});
    files.push_back({"ladders.tsv", "# the cost-error ladders of preset " + name +
                                        ", written by edpreset: run, ladder\n" + sweeps.ladders});
    files.push_back({"preset.mk", mk.text()});
    return files;
}

}  // namespace preset
