// The brute-force oracle of common::bond_order and common::solid_bonds: every pair, every sphere's
// bonds summed in increasing neighbour index. It shares the physics kernels (nearest image, Y_6m,
// the dot product) with the fast routine and none of its neighbour search, so the two must agree
// bit for bit: a difference is a bond the cell list lost or an order of summation it changed.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "solid_order.hpp"

namespace test {

struct BruteForceOrder {
    std::vector<common::Q6m> q;    // unnormalised Σ Y_6m per sphere
    std::vector<int> bonds;        // bonds per sphere
    std::vector<int> solid_bonds;  // solid bonds per sphere
    double solid_fraction = 0.0;
};

inline BruteForceOrder brute_force_order(std::span<const double> xyz, const common::PeriodicBox& box,
                                         const common::SolidRule& rule = {}) {
    const std::size_t n = xyz.size() / 3;
    BruteForceOrder out;
    out.q.assign(n, common::Q6m{});
    out.bonds.assign(n, 0);
    out.solid_bonds.assign(n, 0);
    auto bond = [&](std::size_t i, std::size_t j, common::Separation& d, double& r) {
        d = common::nearest_image(xyz[3 * j] - xyz[3 * i], xyz[3 * j + 1] - xyz[3 * i + 1],
                                  xyz[3 * j + 2] - xyz[3 * i + 2], box);
        r = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
        return i != j && r < rule.cutoff && r != 0.0;
    };
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            common::Separation d;
            double r = 0.0;
            if (!bond(i, j, d, r)) continue;
            common::add_y6m(d, r, out.q[i]);
            ++out.bonds[i];
        }
    std::vector<common::Q6m> unit = out.q;
    for (auto& q : unit) common::normalise_q6m(q);
    int solid = 0;
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            common::Separation d;
            double r = 0.0;
            if (bond(i, j, d, r) && common::q6m_dot(unit[i], unit[j]) > rule.connection) ++out.solid_bonds[i];
        }
        if (out.solid_bonds[i] >= rule.connections) ++solid;
    }
    out.solid_fraction = n ? static_cast<double>(solid) / static_cast<double>(n) : std::nan("");
    return out;
}

}  // namespace test
