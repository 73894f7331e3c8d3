// Orientational order of sphere packings.
#pragma once

#include <string>
#include <vector>

#include "delaunay.hpp"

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
// slab's normal are projected on the plane; bonds are the edges of the periodic plane's Delaunay
// triangulation (delaunay.hpp); q6 = |Σ e^{6iθ}| / B over the B bonds, θ the bond angle to x.
// Plane "xz" (vorticity plane, normal y) or "xy" (shear plane, normal z, images across y moved by
// the Lees–Edwards offset).
// q6 itself is biased up by noise: B bonds of random angles give |Σ e^{6iθ}|² = B on average, so
// q6 ≈ 1/√B for a disordered slab. psi6_squared = (|Σ e^{6iθ}|² − B) / (B (B − 1)), the mean of
// e^{6i(θ_k − θ_l)} over distinct pairs of bonds, has no such term: it averages to |⟨e^{6iθ}⟩|²,
// 0 for bond angles without sixfold order (were the bonds independent; the floor it reaches in a
// dense fluid, whose bonds are not, is measured on random points by the q6 table).
struct PlanarOrder {
    double q6 = 0.0;
    double psi6_squared = 0.0;
    int bonds = 0;
    int points = 0;  // the slab's spheres (a periodic triangulation has 3 bonds a point)
};
PlanarOrder plane_order(const std::vector<double>& u, const std::vector<double>& v, double length, double shift);
// The same from given bonds, counting those with an end whose `counted` is true (empty: all).
PlanarOrder bond_order_of(const std::vector<PlaneBond>& bonds, const std::vector<char>& counted = {});
PlanarOrder planar_q6(const std::vector<Point>& positions, const Box& box, const std::string& plane, double centre,
                      double thickness = 1.0);

// The number density across the gradient direction: spheres per bin of `bin` in y, divided by the
// bin's volume L² bin (one snapshot).
std::vector<double> density_profile(const std::vector<Point>& positions, double length, double bin);

// Histogram of in-plane pair distances within slabs, normalised by the ideal 2D gas: g(r) at the
// bin centres, averaged over the slabs at centres `centres`.
std::vector<double> planar_pair_correlation(const std::vector<Point>& positions, const Box& box,
                                            const std::string& plane, const std::vector<double>& centres,
                                            double thickness, double bin, int bins);

}  // namespace analysis
