// The window `edstat fit` fits over, from --auto (with --below) or --window.
#include "fit_window.hpp"

#include "fit.hpp"
#include "run_data.hpp"
#include "table_reader.hpp"

namespace analysis {

namespace {

std::pair<double, double> parse_window(const std::string& window) {
    const auto colon = window.find(':');
    double t1 = 0.0, t2 = 0.0;
    if (colon == std::string::npos || !parse_number(window.substr(0, colon), t1) ||
        !parse_number(window.substr(colon + 1), t2))
        throw InputError("--window " + window + " is not of the form t1:t2");
    return {t1, t2};
}

}  // namespace

std::pair<double, double> fit_window(const FitWindowOptions& options, const std::vector<double>& x,
                                     const std::vector<double>& y, const std::vector<double>& sigma,
                                     const std::string& input, const std::string& column) {
    if (options.automatic) {
        const auto window = significant_window(x, y, sigma, options.below);
        if (window.first < 0)
            throw InputError(input + ": column " + column + " never stands 3 errors above 0" +
                             (std::isfinite(options.below) ? " below " + std::to_string(options.below) : std::string()));
        return window;
    }
    if (!options.range.empty()) return parse_window(options.range);
    return {0.0, INFINITY};
}

}  // namespace analysis
