// Orientational order of sphere packings.
#pragma once

#include <string>
#include <vector>

#include "solid_order.hpp"

namespace analysis {

struct Point {
    double x = 0.0, y = 0.0, z = 0.0;
};

// The periodic box, sheared or not: images at y ± L are shifted by ± offset in x.
using Box = common::PeriodicBox;

// Global Steinhardt bond order Q6 (Steinhardt, Nelson & Ronchetti, PRB 28, 784 (1983)): bonds to
// every neighbour closer than `cutoff`, Q6 = sqrt(4π/13 Σ_m |⟨Y6m⟩|²), the mean over all bonds.
// Perfect FCC gives 0.5745; a fluid tends to 0 as 1/√bonds. The bonds and their Y6m are those of
// common::bond_order (a cell list: O(N)).
double steinhardt_q6(const std::vector<Point>& positions, const Box& box, double cutoff = 1.4);

// The fraction of solid-like spheres (ten Wolde–Frenkel) is common::solid_fraction.

// The paper's planar q6 in one slab: centres with |coordinate − centre| < thickness/2 along the
// slab's normal are projected on the plane; bonds join pairs closer than `cutoff` in the plane;
// q6 = |Σ e^{6iθ}| / bonds with θ the bond angle to x. Plane "xz" (vorticity plane, normal y) or
// "xy" (shear plane, normal z).
struct PlanarOrder {
    double q6 = 0.0;
    int bonds = 0;
};
PlanarOrder planar_q6(const std::vector<Point>& positions, const Box& box, const std::string& plane, double centre,
                      double thickness = 1.0, double cutoff = 1.4);

// Histogram of in-plane pair distances within slabs, normalised by the ideal 2D gas: g(r) at the
// bin centres, averaged over the slabs at centres `centres`.
std::vector<double> planar_pair_correlation(const std::vector<Point>& positions, const Box& box,
                                            const std::string& plane, const std::vector<double>& centres,
                                            double thickness, double bin, int bins);

}  // namespace analysis
