#include "order.hpp"

#include "delaunay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

namespace analysis {

namespace {

// The separation from `from` to `to` through the nearest image, Lees–Edwards shift applied across y.
Point separation(const Point& from, const Point& to, const Box& box) {
    const common::Separation d = common::nearest_image(to.x - from.x, to.y - from.y, to.z - from.z, box);
    return {d.x, d.y, d.z};
}

std::vector<double> flatten(const std::vector<Point>& positions) {
    std::vector<double> out;
    out.reserve(3 * positions.size());
    for (const Point& p : positions) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}

double coordinate(const Point& p, char axis) { return axis == 'x' ? p.x : axis == 'y' ? p.y : p.z; }

}  // namespace

double steinhardt_q6(const std::vector<Point>& positions, const Box& box, double cutoff) {
    const common::BondOrder order = common::bond_order(flatten(positions), box, cutoff);
    common::Q6m total{};
    double bonds = 0.0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        bonds += static_cast<double>(order.bonds(i));
        for (int m = 0; m <= 6; ++m) total[m] += order.q[i][m];
    }
    if (bonds == 0.0) return std::nan("");
    for (auto& v : total) v /= bonds;
    return std::sqrt(4.0 * std::numbers::pi / 13.0 * common::q6m_norm2(total));
}

PlanarOrder bond_order_of(const std::vector<PlaneBond>& bonds, const std::vector<char>& counted) {
    std::complex<double> sum{0.0, 0.0};
    int count = 0;
    for (const PlaneBond& bond : bonds) {
        if (!counted.empty() && !counted[bond.a] && !counted[bond.b]) continue;
        sum += std::polar(1.0, 6.0 * std::atan2(bond.dv, bond.du));  // the same both ways
        ++count;
    }
    const double b = count;
    if (count < 2) return {std::nan(""), std::nan(""), count, 0};
    return {std::abs(sum) / b, (std::norm(sum) - b) / (b * (b - 1.0)), count, 0};
}

PlanarOrder plane_order(const std::vector<double>& u, const std::vector<double>& v, double length, double shift) {
    PlanarOrder order = bond_order_of(periodic_delaunay(u, v, length, shift));
    order.points = static_cast<int>(u.size());
    return order;
}

PlanarOrder planar_q6(const std::vector<Point>& positions, const Box& box, const std::string& plane, double centre,
                      double thickness) {
    const char normal = plane == "xz" ? 'y' : 'z', other = plane == "xz" ? 'z' : 'y';
    const double L = box.length;
    std::vector<double> u, v;
    for (const Point& p : positions) {
        double d = coordinate(p, normal) - centre;
        d -= L * std::nearbyint(d / L);
        if (std::fabs(d) >= 0.5 * thickness) continue;
        u.push_back(p.x - L * std::floor(p.x / L));
        const double w = coordinate(p, other);
        v.push_back(w - L * std::floor(w / L));
    }
    if (u.size() < 3) return {std::nan(""), std::nan(""), 0, static_cast<int>(u.size())};
    return plane_order(u, v, L, plane == "xy" ? box.offset : 0.0);
}

std::vector<double> density_profile(const std::vector<Point>& positions, double length, double bin) {
    const int bins = static_cast<int>(std::floor(length / bin));
    std::vector<double> density(bins, 0.0);
    const double width = length / bins, volume = length * length * width;
    for (const Point& p : positions) {
        const double y = p.y - length * std::floor(p.y / length);
        density[std::min(bins - 1, static_cast<int>(y / width))] += 1.0 / volume;
    }
    return density;
}

std::vector<double> planar_pair_correlation(const std::vector<Point>& positions, const Box& box,
                                            const std::string& plane, const std::vector<double>& centres,
                                            double thickness, double bin, int bins) {
    const char normal = plane == "xz" ? 'y' : 'z', other = plane == "xz" ? 'z' : 'y';
    const double L = box.length;
    std::vector<double> histogram(bins, 0.0);
    double pairs_norm = 0.0;
    for (const double centre : centres) {
        std::vector<const Point*> slab;
        for (const Point& p : positions) {
            double d = coordinate(p, normal) - centre;
            d -= L * std::nearbyint(d / L);
            if (std::fabs(d) < 0.5 * thickness) slab.push_back(&p);
        }
        const double n = static_cast<double>(slab.size());
        pairs_norm += n * n / (L * L);  // ideal gas: n (n / area) 2πr dr pairs at distance r
        for (std::size_t a = 0; a < slab.size(); ++a)
            for (std::size_t b = 0; b < slab.size(); ++b) {
                if (a == b) continue;
                const Point d = separation(*slab[a], *slab[b], box);
                const double r = std::hypot(d.x, coordinate(d, other));
                const int k = static_cast<int>(r / bin);
                if (k < bins) histogram[k] += 1.0;
            }
    }
    for (int k = 0; k < bins; ++k) {
        const double shell = std::numbers::pi * (std::pow((k + 1) * bin, 2) - std::pow(k * bin, 2));
        histogram[k] = pairs_norm > 0 ? histogram[k] / (pairs_norm * shell) : std::nan("");
    }
    return histogram;
}

}  // namespace analysis
