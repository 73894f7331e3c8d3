#include "channel_balance.hpp"

#include <cmath>

#include "h5file.hpp"
#include "input_error.hpp"

namespace analysis {

namespace h5 = common::h5;

namespace {

struct MeanError {
    double mean = 0.0, error = 0.0;
};

// The mean of per-block values and its standard error (blocks taken as independent).
MeanError over_blocks(const std::vector<double>& values) {
    const double n = static_cast<double>(values.size());
    MeanError out;
    for (const double v : values) out.mean += v / n;
    double squares = 0.0;
    for (const double v : values) squares += (v - out.mean) * (v - out.mean);
    out.error = std::sqrt(squares / (n - 1.0) / n);
    return out;
}

// a / b per block, and its mean and error.
MeanError ratio_over_blocks(const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r;
    for (std::size_t k = 0; k < a.size(); ++k) r.push_back(a[k] / b[k]);
    return over_blocks(r);
}

}  // namespace

Table channel_balance_table(const std::vector<std::string>& paths, int blocks, bool wall_clock, const std::string& command) {
    Table table;
    table.notes = {command,
                   "the channel's balances over production, per run: weight = N g of the free spheres; wall_force the "
                   "rough wall's shear force (the x momentum its beads take per unit time); gravity_power = g sum v_x, "
                   "dissipation the kinetic energy lost per unit time; each the mean over " + std::to_string(blocks) +
                       " blocks of time with its standard error (_err); force_ratio = wall_force / weight and power_ratio "
                       "= dissipation / gravity_power per block; 1 in a steady state"};
    table.columns = {{"run", "-"},          {"free_spheres", "1"},       {"beads", "1"},
                     {"width", "d"},        {"gravity", "d/tau^2"},      {"duration", "tau"},
                     {"mean_flow", "d/tau"}, {"weight", "m d/tau^2"},    {"wall_force", "m d/tau^2"},
                     {"wall_force_err", "m d/tau^2"}, {"force_ratio", "1"}, {"force_ratio_err", "1"},
                     {"gravity_power", "m d^2/tau^3"}, {"gravity_power_err", "m d^2/tau^3"},
                     {"dissipation", "m d^2/tau^3"},   {"dissipation_err", "m d^2/tau^3"},
                     {"power_ratio", "1"},  {"power_ratio_err", "1"}};
    if (wall_clock) table.columns.insert(table.columns.end(), {{"collisions", "1"}, {"wall_s", "s"}, {"collisions_per_second", "1/s"}});
    for (const std::string& path : paths) {
        try {
            const h5::Handle file = h5::open_file(path);
            if (!h5::exists(file, "/results/channel/balance/time"))
                throw InputError(path + ": no /results/channel: not a run of [scene] geometry = \"channel\"");
            const std::string b = "/results/channel/balance/";
            const std::vector<double> time = h5::read_doubles(file, b + "time"), work = h5::read_doubles(file, b + "gravity_work"),
                                      lost = h5::read_doubles(file, b + "dissipated"), bead = h5::read_doubles(file, b + "bead_impulse"),
                                      momentum = h5::read_doubles(file, b + "momentum");
            const std::size_t records = time.size();
            if (records < static_cast<std::size_t>(blocks) + 1)
                throw InputError(path + ": " + std::to_string(records) + " balance records, fewer than --blocks + 1 = " +
                                 std::to_string(blocks + 1) + ": lower [sample] thermo_interval or --blocks");
            const double free_spheres = static_cast<double>(h5::read_int64s(file, "/results/channel/kept").size());
            std::vector<hsize_t> dims;
            h5::read_doubles(file, "/results/channel/beads", &dims);
            const double beads = dims.empty() ? 0.0 : static_cast<double>(dims[0]);
            const double g = h5::read_doubles(file, "/results/channel/gravity").at(0);
            const double width = h5::read_doubles(file, "/results/channel/width").at(0);
            // Block k spans records [k R / B, (k + 1) R / B] of the R − 1 intervals between records.
            std::vector<double> force, power, dissipation, weight_block;
            double flow = 0.0;
            for (int k = 0; k < blocks; ++k) {
                const std::size_t i = k * (records - 1) / blocks, j = (k + 1) * (records - 1) / blocks;
                const double span = time[j] - time[i];
                force.push_back((bead[3 * j] - bead[3 * i]) / span);
                power.push_back((work[j] - work[i]) / span);
                dissipation.push_back((lost[j] - lost[i]) / span);
                weight_block.push_back(free_spheres * g);
            }
            for (std::size_t r = 0; r < records; ++r) flow += momentum[3 * r] / (free_spheres * static_cast<double>(records));
            const MeanError f = over_blocks(force), p = over_blocks(power), d = over_blocks(dissipation),
                            fr = ratio_over_blocks(force, weight_block), pr = ratio_over_blocks(dissipation, power);
            std::string name = path;
            if (const auto slash = name.rfind('/'); slash != std::string::npos) name = name.substr(slash + 1);
            table.row_labels.push_back(name);
            table.rows.push_back({free_spheres, beads, width, g, time.back() - time.front(), flow, free_spheres * g, f.mean,
                                  f.error, fr.mean, fr.error, p.mean, p.error, d.mean, d.error, pr.mean, pr.error});
            if (wall_clock) {
                const double collisions = static_cast<double>(h5::read_int64s(file, "/parameters/counters/collisions").at(0));
                const double seconds = h5::read_doubles(file, "/parameters/counters/wall_time").at(0);
                table.rows.back().insert(table.rows.back().end(), {collisions, seconds, collisions / seconds});
            }
        } catch (const h5::Error& e) {
            throw InputError(path + ": " + e.what());
        }
    }
    return table;
}

}  // namespace analysis
