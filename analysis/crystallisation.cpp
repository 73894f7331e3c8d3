#include "crystallisation.hpp"

#include <cmath>

#include "solid_order.hpp"

namespace analysis {

SolidFractionSeries solid_fraction_series(const RunData& run) {
    if (run.totals.solid_fraction.present) return run.totals.solid_fraction;
    const Frames frames = read_frames(run.path);
    SolidFractionSeries series = run.totals.solid_fraction;
    series.step = frames.steps;
    series.time = frames.times;
    for (std::size_t f = 0; f < frames.positions.size(); ++f)
        series.value.push_back(common::solid_fraction(frames.positions[f], {frames.box_length, frames.offsets[f]}));
    return series;
}

Crystallisation crystallisation(const SolidFractionSeries& series, double threshold) {
    Crystallisation c{std::nan(""), std::nan("")};
    for (std::size_t k = 0; k < series.time.size(); ++k) {
        const double t = series.time[k], value = series.value[k];
        if (series.step[k] >= series.production_start && !(value <= c.production_max)) c.production_max = value;
        if (std::isnan(c.crystallised_at) && value > threshold) c.crystallised_at = t;
    }
    return c;
}

}  // namespace analysis
