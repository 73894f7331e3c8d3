#include "parameters_table.hpp"

#include <cmath>
#include <filesystem>

#include "hard_spheres.hpp"

namespace analysis {

Table parameters_table(const std::vector<RunParameters>& runs, const std::string& command) {
    Table table;
    table.notes = {command,
                   "one row per run: its parameters as its stored config states them, the box edge of its first "
                   "frame, and the hard-sphere values of its state point (common/hard_spheres.hpp): number_density "
                   "= 6 phi/pi; Z_CS and g_CS the Carnahan-Starling compressibility factor and contact value; "
                   "mean_free_time_enskog_T0 Enskog's at the initial temperature T0; sound_speed_T1 the adiabatic "
                   "sound speed and nu_enskog_T1 Enskog's kinematic viscosity at T = 1 (both scale as sqrt(T))"};
    table.columns = {{"run", ""},
                     {"start", ""},
                     {"correlator", ""},
                     {"phi", "1"},
                     {"restitution", "1"},
                     {"shear_rate", "1/tau"},
                     {"tc_time", "tau"},
                     {"N", "1"},
                     {"seed", "1"},
                     {"T0", "m d^2/tau^2"},
                     {"equilibration", "collisions/sphere"},
                     {"production", "collisions/sphere"},
                     {"blocks", "1"},
                     {"interval", "tau"},
                     {"thermo_interval", "tau"},
                     {"snapshot_interval", "tau"},
                     {"box_length", "d"},
                     {"number_density", "1/d^3"},
                     {"Z_CS", "1"},
                     {"g_CS", "1"},
                     {"mean_free_time_enskog_T0", "tau"},
                     {"sound_speed_T1", "d/tau"},
                     {"nu_enskog_T1", "d^2/tau"}};
    for (const RunParameters& run : runs) {
        const StatePoint& s = run.state;
        const RunProtocol& p = run.protocol;
        const double phi = s.packing_fraction;
        table.row_labels.push_back(std::filesystem::path(run.path).stem().string());
        table.row_words.push_back({p.start, p.correlator});
        table.rows.push_back({phi, s.restitution, s.shear_rate, s.tc_time, static_cast<double>(s.particles),
                              static_cast<double>(s.seed), s.temperature, p.equilibration, p.production,
                              static_cast<double>(p.blocks), p.interval, p.thermo_interval, p.snapshot_interval,
                              run.box_length, common::number_density(phi), common::carnahan_starling_z(phi),
                              common::carnahan_starling_contact(phi), common::enskog_mean_free_time(phi, s.temperature),
                              common::sound_speed_at_unit_temperature(phi),
                              common::enskog_kinematic_viscosity_at_unit_temperature(phi)});
    }
    return table;
}

}  // namespace analysis
