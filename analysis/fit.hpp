// Weighted nonlinear least squares of a table column (GSL's gsl_multifit_nlinear, trust region):
//   power      y = A t^(-alpha)
//   exp        y = A exp(-t / tau)
//   stretched  y = A exp(-(t / tau)^beta)
// Weights 1/σ² from the column's error column. The model's errors, from (JᵀWJ)⁻¹, treat the lags
// as independent; neighbouring multiple-tau lags share their blocks, so these come out far too
// small (some 60× for the sheared tails). The errors from the data refit the jackknife replicates
// of the column instead (jackknife_errors), and the window's own influence is measured by moving
// its ends (window_systematic).
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace analysis {

struct FitResult {
    std::string model;
    std::vector<std::string> names;
    std::vector<double> values, errors;
    double chi2 = 0.0;
    int points = 0;
    double t_min = 0.0, t_max = 0.0;
    double chi2_per_dof() const { return chi2 / (points - static_cast<int>(values.size())); }
};

// Errors of the parameters from the data: the same fit (window and weights) of each delete-one
// replicate y_b of the column, σ_J² = (B − 1)/B Σ_b (p_b − p̄)² (Efron & Stein), and the 95 %
// interval p ± t σ_J with t Student's 97.5 % point on B − 1 degrees of freedom (2.26 for 10 blocks).
struct DataErrors {
    std::vector<double> errors, low, high;  // per parameter
    int degrees_of_freedom = 0;             // B − 1
};
DataErrors jackknife_errors(const FitResult& full, const std::vector<double>& t,
                            const std::vector<std::vector<double>>& replicates, const std::vector<double>& sigma);

// The largest change of each parameter when either end of the window moves by a factor √2 either
// way (the moved windows that still hold enough points).
std::vector<double> window_systematic(const FitResult& full, const std::vector<double>& t, const std::vector<double>& y,
                                      const std::vector<double>& sigma);

// Student's t at probability 0.975 on `dof` degrees of freedom.
double student_t_975(int dof);

// Where a power law holds: the longest run of lags inside [t_min, t_max] whose local exponent
// −d ln|y| / d ln t agrees with alpha within its 95 % band (t_975 σ) and is resolved (that band
// narrower than ±0.5). A power law is claimed only when that run spans half a decade or more.
struct PowerLawRange {
    bool found = false;
    double from = 0.0, to = 0.0;
};
PowerLawRange flat_range(const std::vector<double>& t, const std::vector<double>& exponent,
                         const std::vector<double>& exponent_err, double alpha, int dof, double t_min, double t_max);

// Everything a fit table reports beside the fit itself.
struct FitErrors {
    DataErrors data;                  // no replicates: degrees_of_freedom 0
    std::vector<double> systematic;   // per parameter
    PowerLawRange range;              // power law only
};

// Fits the points with t in [t_min, t_max]; throws InputError when fewer points than parameters + 1.
FitResult fit_model(const std::string& model, const std::vector<double>& t, const std::vector<double>& y,
                    const std::vector<double>& sigma, double t_min, double t_max);

// The largest window starting at the first t > 0 (and, when `below` is finite, at the first point
// where y < below: the tail) over which |y| > 3σ holds without a break.
std::pair<double, double> significant_window(const std::vector<double>& t, const std::vector<double>& y,
                                             const std::vector<double>& sigma,
                                             double below = INFINITY);

}  // namespace analysis
