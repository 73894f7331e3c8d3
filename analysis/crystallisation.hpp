// When a run crystallised, from the crystallisation watch: the solid fraction (ten Wolde,
// Ruiz-Montero & Frenkel, J. Chem. Phys. 104, 9932 (1996)) that edsim records at the start, the
// start of production, every snapshot, every block's end and the end (/results/solid_fraction).
#pragma once

#include "run_data.hpp"

namespace analysis {

// The solid fraction above which a state counts as crystalline: 0.1, measured on compressed starts
// (analysis/README.md has the numbers). The stable fluid at φ = 0.50 reads at most 0.0023 at
// N = 4000 and 0.010 at N = 500 over 2×10⁴ collisions per sphere; every compressed fluid at
// φ = 0.55 and 0.58 crystallised within 120 τ, and on the way the N = 500 ones crossed 0.02 and
// 0.05 with clusters that dissolved again (down to 0 and 0.02 afterwards, one 85 τ before it grew)
// while none fell back below 0.05 after passing 0.1. Crystals read far above: FCC 0.64–0.91 at
// φ = 0.50 (superheated; 0.72–0.84 at N = 4000), 0.997 and more at 0.55 and 0.58, crystals grown
// from the fluid 0.83–0.99.
// The 2 % is within twice the small fluid's noise.
inline constexpr double crystallised_solid_fraction = 0.1;

// The watch's records of a run; for a run file of an engine before the watch, the solid fraction
// of each stored snapshot instead (the production snapshots and the final state: no record at
// t = 0 then).
SolidFractionSeries solid_fraction_series(const RunData& run);

struct Crystallisation {
    // The largest solid fraction of the records from the start of production on; NaN if none.
    double production_max = 0.0;
    // The time of the first record above the threshold, from t = 0 on; NaN if none.
    double crystallised_at = 0.0;
};
Crystallisation crystallisation(const SolidFractionSeries& series, double threshold = crystallised_solid_fraction);

}  // namespace analysis
