// Local bond order and solid-like spheres after ten Wolde, Ruiz-Montero & Frenkel, J. Chem. Phys.
// 104, 9932 (1996): every sphere gets the sum over its bonds (neighbours closer than a cut-off) of
// the spherical harmonics Y_6m of the bond direction; normalised, these q6m vectors of two bonded
// spheres are nearly parallel in a crystal and unrelated in a fluid. A bond whose two vectors have a
// dot product above 0.7 is a solid bond (a "connection"), and a sphere with at least 7 of them is
// solid-like. The engine (the crystallisation watch) and the analysis (Q6, q6 tables) both use it.
//
// Neighbours are found with a cell list, so a whole configuration costs O(N). Each sphere's bonds
// are summed in increasing neighbour index, which makes the result bit for bit that of a brute-force
// loop over all pairs in index order (tests/solid_order_oracle.hpp is that loop).
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "nearest_image.hpp"

namespace common {

// q_6m for m = 0..6; the m < 0 components follow from q_6,−m = (−1)^m conj(q_6m).
using Q6m = std::array<std::complex<double>, 7>;

// Adds Y_6m of the direction of bond d (|d| = r > 0), m = 0..6, to q. Normalisation and phase are
// those of gsl_sf_legendre_sphPlm(6, m, cos θ) e^{imφ}, written out as polynomials in cos θ times
// ((d_x + i d_y)/r)^m = sin^m θ e^{imφ}: no trigonometric call per bond.
void add_y6m(const Separation& d, double r, Q6m& q);

// Σ_{m=−6..6} |q_6m|² and Σ_{m=−6..6} a_6m conj(b_6m) (real, since both sets obey the symmetry above).
double q6m_norm2(const Q6m& q);
double q6m_dot(const Q6m& a, const Q6m& b);
// q / |q|, or q unchanged when it is zero (a sphere without bonds).
void normalise_q6m(Q6m& q);

// The cut-off 1.4 d lies near the first minimum of g(r) in the dense fluid (docs/design.md: the Q6 uses
// the same); 0.7 and 7 are the rule's thresholds (ten Wolde et al.; this project's choice since
// analysis/order.cpp had it).
struct SolidRule {
    double cutoff = 1.4;
    double connection = 0.7;  // a bond is solid where q6(i)·q6*(j) exceeds this
    int connections = 7;      // a sphere is solid-like with at least this many solid bonds
};

// Every sphere's bonds: the neighbours closer than `cutoff` through the nearest image (and not at
// distance 0), in increasing index, as compressed rows: sphere i's are index[begin[i] .. begin[i+1]).
// `q` holds each sphere's unnormalised Σ_bonds Y_6m, summed in that order.
struct BondOrder {
    std::vector<std::int64_t> begin;
    std::vector<std::int32_t> index;
    std::vector<Q6m> q;
    std::size_t bonds(std::size_t i) const { return static_cast<std::size_t>(begin[i + 1] - begin[i]); }
};

// `positions` is [N][3] (x, y, z of each sphere, anywhere: coordinates are wrapped for the cell
// list only). N may be at most 2^31 − 1.
BondOrder bond_order(std::span<const double> positions, const PeriodicBox& box, double cutoff);

// The number of solid bonds of every sphere (its "connections").
std::vector<int> solid_bonds(std::span<const double> positions, const PeriodicBox& box, const SolidRule& rule = {});

// The fraction of solid-like spheres; NaN for no spheres.
double solid_fraction(std::span<const double> positions, const PeriodicBox& box, const SolidRule& rule = {});

}  // namespace common
