// The fit table `edstat fit` writes: one fit of a table column and its errors as a one-row table.
#pragma once

#include <string>

#include "fit.hpp"
#include "table.hpp"

namespace analysis {

// The result of a fit as a one-row table, with its errors from the data where the input had
// replicates (fit.hpp); for a power law the header also says whether the local exponent shows a
// power-law range and how many errors the exponent lies from 3/2, 5/2, 7/2 and 15/4.
Table fit_table(const FitResult& fit, const FitErrors& errors, const std::string& command, const std::string& input,
                const std::string& column);

}  // namespace analysis
