// Weighted nonlinear least squares of a table column (GSL's gsl_multifit_nlinear, trust region):
//   power      y = A t^(-alpha)
//   exp        y = A exp(-t / tau)
//   stretched  y = A exp(-(t / tau)^beta)
// Weights 1/σ² from the column's error column; standard errors from (JᵀWJ)⁻¹, not rescaled by
// χ²/dof (which is reported beside them so a reader can judge the model).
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
    double aic() const { return chi2 + 2.0 * static_cast<double>(values.size()); }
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
