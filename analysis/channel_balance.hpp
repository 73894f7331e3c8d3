// The driven channel's balances from its run file (/results/channel/balance, edsim's channel):
// in a steady state the rough wall's shear force carries the weight of the free spheres, and
// gravity's power equals the rate of dissipation. Each rate is the mean over blocks of production
// (the balance records split into `blocks` stretches of time), with the standard error of that mean.
#pragma once

#include <string>
#include <vector>

#include "table.hpp"

namespace analysis {

// One row per run file. Throws InputError naming the file when it holds no channel, or fewer
// balance records than blocks + 1. With `wall_clock`, each run's wall seconds and collisions per
// second as well (a table of speed: not reproducible, never hashed).
Table channel_balance_table(const std::vector<std::string>& paths, int blocks, bool wall_clock, const std::string& command);

}  // namespace analysis
