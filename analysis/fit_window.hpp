// The window `edstat fit` fits over, made from its --window, --auto and --below.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace analysis {

// What the command line asked for: --auto, the significant window (fit.hpp's significant_window,
// the tail from where the column first falls below `below` when that is finite); else --window
// "t1:t2"; else every x.
struct FitWindowOptions {
    std::string range;
    bool automatic = false;
    double below = INFINITY;
};

// [t1, t2] of the x column. Throws InputError when the range is not t1:t2, or, naming the table
// `input` and its `column`, when the column never stands three errors above 0.
std::pair<double, double> fit_window(const FitWindowOptions& options, const std::vector<double>& x,
                                     const std::vector<double>& y, const std::vector<double>& sigma,
                                     const std::string& input, const std::string& column);

}  // namespace analysis
