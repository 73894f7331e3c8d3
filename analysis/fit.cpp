#include "fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <memory>

#include "blocks.hpp"
#include "run_data.hpp"

namespace analysis {

namespace {

struct Points {
    std::vector<double> t, y, sigma;
    std::string model;
};

// Model value and its gradient in the parameters p at time t.
double evaluate(const std::string& model, const double* p, double t, double* gradient) {
    if (model == "power") {
        const double v = p[0] * std::pow(t, -p[1]);
        if (gradient) {
            gradient[0] = std::pow(t, -p[1]);
            gradient[1] = -v * std::log(t);
        }
        return v;
    }
    if (model == "exp") {
        const double e = std::exp(-t / p[1]);
        if (gradient) {
            gradient[0] = e;
            gradient[1] = p[0] * e * t / (p[1] * p[1]);
        }
        return p[0] * e;
    }
    // stretched
    const double s = std::pow(t / p[1], p[2]);
    const double e = std::exp(-s);
    if (gradient) {
        gradient[0] = e;
        gradient[1] = p[0] * e * s * p[2] / p[1];
        gradient[2] = -p[0] * e * s * std::log(t / p[1]);
    }
    return p[0] * e;
}

int residuals(const gsl_vector* x, void* data, gsl_vector* f) {
    const Points& d = *static_cast<const Points*>(data);
    for (std::size_t i = 0; i < d.t.size(); ++i)
        gsl_vector_set(f, i, evaluate(d.model, x->data, d.t[i], nullptr) - d.y[i]);
    return GSL_SUCCESS;
}

int jacobian(const gsl_vector* x, void* data, gsl_matrix* J) {
    const Points& d = *static_cast<const Points*>(data);
    double g[3];
    for (std::size_t i = 0; i < d.t.size(); ++i) {
        evaluate(d.model, x->data, d.t[i], g);
        for (std::size_t k = 0; k < J->size2; ++k) gsl_matrix_set(J, i, k, g[k]);
    }
    return GSL_SUCCESS;
}

// Starting values from straight-line fits of ln y against ln t (power) or t (exponential).
std::vector<double> initial_guess(const Points& d) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t i = 0; i < d.t.size(); ++i) {
        if (d.y[i] <= 0) continue;
        const double x = d.model == "power" ? std::log(d.t[i]) : d.t[i];
        const double y = std::log(d.y[i]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
        ++n;
    }
    const double slope = n > 1 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : -1.0;
    const double intercept = n > 0 ? (sy - slope * sx) / n : 0.0;
    if (d.model == "power") return {std::exp(intercept), -slope};
    const double tau = slope < 0 ? -1.0 / slope : d.t.back();
    if (d.model == "exp") return {std::exp(intercept), tau};
    return {std::exp(intercept), tau, 1.0};
}

}  // namespace

FitResult fit_model(const std::string& model, const std::vector<double>& t, const std::vector<double>& y,
                    const std::vector<double>& sigma, double t_min, double t_max) {
    if (model != "power" && model != "exp" && model != "stretched")
        throw InputError("fit: model '" + model + "' is not one of power, exp, stretched");
    Points d;
    d.model = model;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t_min && t[i] <= t_max && t[i] > 0 && sigma[i] > 0 && std::isfinite(y[i])) {
            d.t.push_back(t[i]);
            d.y.push_back(y[i]);
            d.sigma.push_back(sigma[i]);
        }
    const std::size_t p = model == "stretched" ? 3 : 2;
    if (d.t.size() < p + 1)
        throw InputError("fit: the window " + std::to_string(t_min) + ":" + std::to_string(t_max) + " holds " +
                         std::to_string(d.t.size()) + " usable points; the " + model + " model needs at least " +
                         std::to_string(p + 1));
    const std::size_t n = d.t.size();
    std::vector<double> start = initial_guess(d), weights(n);
    for (std::size_t i = 0; i < n; ++i) weights[i] = 1.0 / (d.sigma[i] * d.sigma[i]);

    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = residuals;
    fdf.df = jacobian;
    fdf.n = n;
    fdf.p = p;
    fdf.params = &d;
    gsl_multifit_nlinear_parameters settings = gsl_multifit_nlinear_default_parameters();
    const std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> work(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &settings, n, p), gsl_multifit_nlinear_free);
    gsl_vector_view x0 = gsl_vector_view_array(start.data(), p);
    gsl_vector_view w = gsl_vector_view_array(weights.data(), n);
    gsl_multifit_nlinear_winit(&x0.vector, &w.vector, &fdf, work.get());
    int info = 0;
    gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, work.get());

    FitResult out;
    out.model = model;
    out.names = model == "power" ? std::vector<std::string>{"A", "alpha"}
              : model == "exp"   ? std::vector<std::string>{"A", "tau"}
                                 : std::vector<std::string>{"A", "tau", "beta"};
    const gsl_vector* best = gsl_multifit_nlinear_position(work.get());
    const std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> covariance(gsl_matrix_alloc(p, p), gsl_matrix_free);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(work.get()), 0.0, covariance.get());
    for (std::size_t k = 0; k < p; ++k) {
        out.values.push_back(gsl_vector_get(best, k));
        out.errors.push_back(std::sqrt(gsl_matrix_get(covariance.get(), k, k)));
    }
    double chi2 = 0.0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(work.get()), gsl_multifit_nlinear_residual(work.get()), &chi2);
    out.chi2 = chi2;
    out.points = static_cast<int>(n);
    out.t_min = d.t.front();
    out.t_max = d.t.back();
    return out;
}

double student_t_975(int dof) { return dof > 0 ? gsl_cdf_tdist_Pinv(0.975, dof) : std::nan(""); }

DataErrors jackknife_errors(const FitResult& full, const std::vector<double>& t,
                            const std::vector<std::vector<double>>& replicates, const std::vector<double>& sigma) {
    DataErrors out;
    const std::size_t p = full.values.size(), b = replicates.size();
    out.degrees_of_freedom = static_cast<int>(b) - 1;
    std::vector<std::vector<double>> values(p);
    for (const auto& y : replicates) {
        const FitResult f = fit_model(full.model, t, y, sigma, full.t_min, full.t_max);
        for (std::size_t k = 0; k < p; ++k) values[k].push_back(f.values[k]);
    }
    const double quantile = student_t_975(out.degrees_of_freedom);
    for (std::size_t k = 0; k < p; ++k) {
        const double error = jackknife_error(values[k]);
        out.errors.push_back(error);
        out.low.push_back(full.values[k] - quantile * error);
        out.high.push_back(full.values[k] + quantile * error);
    }
    return out;
}

std::vector<double> window_systematic(const FitResult& full, const std::vector<double>& t, const std::vector<double>& y,
                                      const std::vector<double>& sigma) {
    std::vector<double> largest(full.values.size(), 0.0);
    const double step = std::sqrt(2.0);
    const std::pair<double, double> moved[] = {{full.t_min * step, full.t_max}, {full.t_min / step, full.t_max},
                                               {full.t_min, full.t_max * step}, {full.t_min, full.t_max / step}};
    for (const auto& [from, to] : moved) {
        FitResult f;
        try {
            f = fit_model(full.model, t, y, sigma, from, to);
        } catch (const InputError&) {
            continue;  // too few points left in that window
        }
        for (std::size_t k = 0; k < largest.size(); ++k)
            if (std::isfinite(f.values[k])) largest[k] = std::max(largest[k], std::fabs(f.values[k] - full.values[k]));
    }
    return largest;
}

PowerLawRange flat_range(const std::vector<double>& t, const std::vector<double>& exponent,
                         const std::vector<double>& exponent_err, double alpha, int dof, double t_min, double t_max) {
    const double quantile = student_t_975(std::max(dof, 1));
    PowerLawRange best;
    double from = -1.0, to = -1.0;
    auto close = [&] {
        if (from > 0 && (!best.found || to / from > best.to / best.from) && std::log10(to / from) >= 0.5)
            best = {true, from, to};
        from = to = -1.0;
    };
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < t_min || t[i] > t_max) continue;
        const double band = quantile * exponent_err[i];
        const bool flat = std::isfinite(exponent[i]) && std::isfinite(band) && band <= 0.5 &&
                          std::fabs(exponent[i] - alpha) <= band;
        if (flat) {
            if (from < 0) from = t[i];
            to = t[i];
        } else {
            close();
        }
    }
    close();
    return best;
}

std::pair<double, double> significant_window(const std::vector<double>& t, const std::vector<double>& y,
                                             const std::vector<double>& sigma, double below) {
    double first = -1.0, last = -1.0;
    std::size_t start = 0;
    while (start < t.size() && !(y[start] < below)) ++start;
    for (std::size_t i = start; i < t.size(); ++i) {
        if (t[i] <= 0) continue;
        if (!(std::fabs(y[i]) > 3.0 * sigma[i])) break;
        if (first < 0) first = t[i];
        last = t[i];
    }
    return {first, last};
}

}  // namespace analysis
