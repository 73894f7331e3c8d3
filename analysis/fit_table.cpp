// The fit table: one fit of a table column (`edstat fit`) as a one-row table with its errors.
#include "fit_table.hpp"

// GCC 12 warns wrongly about std::string concatenation here (GCC bug 105651, fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <cmath>
#include <filesystem>

namespace analysis {

Table fit_table(const FitResult& fit, const FitErrors& errors, const std::string& command, const std::string& input,
                const std::string& column) {
    Table table;
    const std::string formula = fit.model == "power" ? "A t^(-alpha)"
                              : fit.model == "exp"   ? "A exp(-t/tau)"
                                                     : "A exp(-(t/tau)^beta)";
    const bool from_data = errors.data.degrees_of_freedom >= 1;
    table.notes = {command, "input: " + std::filesystem::path(input).filename().string() + ", column " + column,
                   "model: " + column + " = " + formula + ", weights 1/err^2",
                   "window: " + format_number(fit.t_min) + " .. " + format_number(fit.t_max) + ", " +
                       std::to_string(fit.points) + " points",
                   from_data ? "errors (_err) from the data: the fit repeated on the " +
                                   std::to_string(errors.data.degrees_of_freedom + 1) +
                                   " jackknife replicates of the column; _lo .. _hi the 95 % interval (Student t, " +
                                   std::to_string(errors.data.degrees_of_freedom) + " degrees of freedom)"
                             : "errors (_err) from the model, (J^T W J)^-1: the table has no replicates of the column, "
                               "so no interval from the data (_lo, _hi are nan)",
                   "_syst: the largest change when either window end moves by a factor sqrt(2); _model_err: "
                   "(J^T W J)^-1, which treats the lags as independent"};
    const auto error_of = [&](std::size_t k) { return from_data ? errors.data.errors[k] : fit.errors[k]; };
    if (fit.model == "power") {
        const double alpha = fit.values[1], error = error_of(1);
        table.notes.push_back("alpha = " + format_number(alpha) + " +- " + format_number(error) +
                              (from_data ? ", 95 % interval " + format_number(errors.data.low[1]) + " .. " +
                                               format_number(errors.data.high[1])
                                         : std::string()) +
                              ", window systematic " + format_number(errors.systematic[1]));
        table.notes.push_back(errors.range.found ? "power-law range: the local exponent is flat within its band from " +
                                                       format_number(errors.range.from) + " to " +
                                                       format_number(errors.range.to)
                                                 : "no power-law range: the local exponent is not flat within its band "
                                                   "over half a decade of the window (or the table has no exponent)");
        std::string distances = "errors from alpha to 3/2, 5/2, 7/2, 15/4:";
        for (const double candidate : {1.5, 2.5, 3.5, 3.75})
            distances += " " + format_number(std::round((alpha - candidate) / error * 100.0) / 100.0);
        table.notes.push_back(distances);
    }
    table.columns.push_back({"model", ""});
    for (std::size_t k = 0; k < fit.names.size(); ++k)
        for (const char* suffix : {"", "_err", "_lo", "_hi", "_syst", "_model_err"})
            table.columns.push_back({fit.names[k] + suffix, ""});
    for (const char* name : {"chi2_per_dof", "replicates", "power_law", "flat_from", "flat_to", "points", "t_min", "t_max"})
        table.columns.push_back({name, ""});
    std::vector<double> row;
    const double nan = std::nan("");
    for (std::size_t k = 0; k < fit.names.size(); ++k)
        row.insert(row.end(), {fit.values[k], error_of(k), from_data ? errors.data.low[k] : nan,
                               from_data ? errors.data.high[k] : nan, errors.systematic[k], fit.errors[k]});
    const bool power = fit.model == "power";
    row.insert(row.end(), {fit.chi2_per_dof(), from_data ? errors.data.degrees_of_freedom + 1.0 : 0.0,
                           power ? (errors.range.found ? 1.0 : 0.0) : nan, power && errors.range.found ? errors.range.from : nan,
                           power && errors.range.found ? errors.range.to : nan, static_cast<double>(fit.points), fit.t_min,
                           fit.t_max});
    table.rows.push_back(row);
    table.row_labels.push_back(fit.model);
    return table;
}

}  // namespace analysis
