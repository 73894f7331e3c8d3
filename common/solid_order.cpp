#include "solid_order.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace common {

namespace {

// Y_6m(θ, φ) = K_m A_m(cos θ) (sin θ e^{iφ})^m, from the associated Legendre functions with the
// Condon–Shortley phase (GSL's convention), P_6^m(x) = F_m A_m(x) sin^m θ:
//   P_6^0 = (1/16)(231x⁶ − 315x⁴ + 105x² − 5),  P_6^1 = −(21/8) x (33x⁴ − 30x² + 5) sin θ,
//   P_6^2 = (105/8)(33x⁴ − 18x² + 1) sin²θ,     P_6^3 = −(315/2) x (11x² − 3) sin³θ,
//   P_6^4 = (945/2)(11x² − 1) sin⁴θ,            P_6^5 = −10395 x sin⁵θ,  P_6^6 = 10395 sin⁶θ,
// and K_m = F_m √(13/(4π) (6−m)!/(6+m)!), evaluated once in double precision (a test compares
// every Y_6m with GSL's):
constexpr double y6_constant[7] = {0.06356920226762842, -0.41197551630114077, 0.3256952429338579, -0.6513904858677158,
                                   0.35678126285399797, -1.673452458100098,   0.48308411358006625};

}  // namespace

void add_y6m(const Separation& d, double r, Q6m& q) {
    const double inverse_r = 1.0 / r;
    const double c = d.z * inverse_r, c2 = c * c;
    // The polynomials A_m(c), m = 0..6.
    const double a[7] = {((231.0 * c2 - 315.0) * c2 + 105.0) * c2 - 5.0,
                         c * ((33.0 * c2 - 30.0) * c2 + 5.0),
                         (33.0 * c2 - 18.0) * c2 + 1.0,
                         c * (11.0 * c2 - 3.0),
                         11.0 * c2 - 1.0,
                         c,
                         1.0};
    // u^m with u = (d_x + i d_y)/r = sin θ e^{iφ}, multiplied out by hand: std::complex's operator*
    // checks for infinities through a library call, which would dominate this loop.
    const double ux = d.x * inverse_r, uy = d.y * inverse_r;
    double re = 1.0, im = 0.0;
    for (int m = 0; m <= 6; ++m) {
        const double w = y6_constant[m] * a[m];
        q[m] += std::complex<double>(w * re, w * im);
        const double next_re = re * ux - im * uy;
        im = re * uy + im * ux;
        re = next_re;
    }
}

double q6m_norm2(const Q6m& q) {
    double sum = q[0].real() * q[0].real() + q[0].imag() * q[0].imag();
    for (int m = 1; m <= 6; ++m) sum += 2.0 * (q[m].real() * q[m].real() + q[m].imag() * q[m].imag());
    return sum;
}

double q6m_dot(const Q6m& a, const Q6m& b) {
    // m and −m together give twice the real part of a_m conj(b_m).
    double sum = a[0].real() * b[0].real() + a[0].imag() * b[0].imag();
    for (int m = 1; m <= 6; ++m) sum += 2.0 * (a[m].real() * b[m].real() + a[m].imag() * b[m].imag());
    return sum;
}

void normalise_q6m(Q6m& q) {
    const double norm2 = q6m_norm2(q);
    if (!(norm2 > 0.0)) return;
    const double norm = std::sqrt(norm2);
    for (auto& v : q) v = {v.real() / norm, v.imag() / norm};
}

namespace {

// Spheres sorted into cubic cells at least `cutoff` wide, so that every neighbour of a sphere lies
// in the 27 cells around it (across the sheared face, around its Lees–Edwards-shifted column).
// Fewer than 3 cells a side would visit cells twice: such a box is one cell.
struct CellList {
    int cells = 1;  // per side
    double width = 0.0;
    std::vector<std::int64_t> start;   // the slots of cell c: start[c] .. start[c+1]
    std::vector<std::int32_t> sphere;  // the sphere in each slot: by cell, increasing index within one
    std::vector<double> x, y, z;       // its coordinates (copied bit for bit), slot by slot

    int coordinate(double v, double L) const {
        const int c = static_cast<int>(std::floor((v - L * std::floor(v / L)) / width));
        return std::clamp(c, 0, cells - 1);  // v − L floor(v/L) may round to L itself
    }
    int cell(int cx, int cy, int cz) const { return (cx * cells + cy) * cells + cz; }
};

CellList make_cell_list(std::span<const double> positions, const PeriodicBox& box, double cutoff) {
    CellList list;
    const double L = box.length;
    const std::size_t n = positions.size() / 3;
    // A hair wider than the cut-off, so that a coordinate rounded at a cell face cannot hide a
    // neighbour two cells away; at most N cells, which a dilute box needs no more than, and whose
    // count must not outgrow memory.
    const double fit =
        std::min(std::floor(L / (cutoff * (1.0 + 1e-9))), std::floor(std::cbrt(static_cast<double>(n)) + 1e-9));
    list.cells = fit >= 3.0 ? static_cast<int>(fit) : 1;
    list.width = L / list.cells;
    const std::size_t total = static_cast<std::size_t>(list.cells) * list.cells * list.cells;
    std::vector<std::int32_t> cell_of(n);
    list.start.assign(total + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const double* p = &positions[3 * i];
        cell_of[i] = list.cell(list.coordinate(p[0], L), list.coordinate(p[1], L), list.coordinate(p[2], L));
        ++list.start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < total; ++c) list.start[c + 1] += list.start[c];
    std::vector<std::int64_t> fill(list.start.begin(), list.start.end() - 1);
    list.sphere.resize(n);
    list.x.resize(n);
    list.y.resize(n);
    list.z.resize(n);
    for (std::size_t i = 0; i < n; ++i) {  // a counting sort: increasing index within each cell
        const std::int64_t k = fill[cell_of[i]]++;
        list.sphere[k] = static_cast<std::int32_t>(i);
        list.x[k] = positions[3 * i];
        list.y[k] = positions[3 * i + 1];
        list.z[k] = positions[3 * i + 2];
    }
    return list;
}

// The bonds slot by slot, the cell list's order (neighbours in memory are neighbours in space):
// neighbours of slot k are slots neighbour[begin[k] .. begin[k+1]), in increasing sphere index.
struct SlotBonds {
    CellList list;
    std::vector<std::int64_t> begin;
    std::vector<std::int32_t> neighbour;
    std::vector<Q6m> q;
};

struct Candidate {
    std::int32_t j, slot;
    Separation d;
    double r;
};

SlotBonds slot_bonds(std::span<const double> positions, const PeriodicBox& box, double cutoff) {
    if (positions.size() % 3 != 0) throw std::invalid_argument("bond_order: positions are not [N][3]");
    const std::size_t n = positions.size() / 3;
    if (n > 2147483647u) throw std::invalid_argument("bond_order: more than 2^31 - 1 spheres");
    if (!(box.length > 0.0) || !std::isfinite(box.length) || !std::isfinite(box.offset) || !(cutoff > 0.0))
        throw std::invalid_argument("bond_order: the box edge and the cut-off must be positive and finite");
    // Coordinates within 2^40 box lengths of the origin: every difference then rounds to its image
    // exactly in the prefilter's inline arithmetic (which holds below 2^51).
    const double far = 1099511627776.0 * box.length;
    for (const double v : positions)
        if (!(std::fabs(v) < far))
            throw std::invalid_argument("bond_order: a coordinate is not finite or lies 2^40 boxes away");
    SlotBonds out;
    out.list = make_cell_list(positions, box, cutoff);
    const CellList& list = out.list;
    const double L = box.length, inverse_L = 1.0 / L;
    const int cells = list.cells;
    // The prefilter computes the nearest image as nearest_image does, with 1/L multiplied for / L:
    // the same image, so the same bits, except where a coordinate difference sits on half a box
    // length, and such pairs are half a box (> cutoff) apart either way. The margin only makes it
    // plainly a superset of the bonds; nearest_image itself decides.
    const double prefilter = cutoff * (1.0 + 1e-6) * cutoff * (1.0 + 1e-6);
    constexpr double shift = 6755399441055744.0;
    out.q.assign(n, Q6m{});
    out.begin.assign(n + 1, 0);
    out.neighbour.reserve(16 * n);
    std::vector<Candidate> kept;
    std::vector<std::uint64_t> keys;
    std::int64_t most = 0;  // the most slots of three cells in a row: r2's size, set once
    for (std::size_t c = 0; c + 1 < list.start.size(); ++c) most = std::max(most, list.start[c + 1] - list.start[c]);
    std::vector<double> r2(static_cast<std::size_t>(3 * most));
    // Slot ranges to scan: cells are numbered with z fastest, so the three cells z − 1, z, z + 1 of
    // one column are one range of slots (two where the column wraps around the box).
    std::int64_t range[18][2];
    for (std::size_t k = 0; k < n; ++k) {
        const std::int32_t i = list.sphere[k];
        const double px = list.x[k], py = list.y[k], pz = list.z[k];
        // The cells to scan: rows y ± 1; across the sheared face (a row beyond the box) the images
        // are shifted by ∓offset in x, so the columns are those around x ± offset.
        int ranges = 0;
        auto add = [&](int cx, int cy, int z_first, int z_last) {
            range[ranges][0] = list.start[list.cell(cx, cy, z_first)];
            range[ranges][1] = list.start[list.cell(cx, cy, z_last) + 1];
            ++ranges;
        };
        if (cells == 1) {
            add(0, 0, 0, 0);
        } else {
            const int cy = list.coordinate(py, L), cz = list.coordinate(pz, L);
            for (int dy = -1; dy <= 1; ++dy) {
                const int row = cy + dy;
                const double image = row < 0 ? -1.0 : row >= cells ? 1.0 : 0.0;  // the row is the image at y ∓ L
                const int cx = list.coordinate(px - image * box.offset, L);
                for (int dx = -1; dx <= 1; ++dx) {
                    const int column = (cx + dx + cells) % cells, y_cell = (row + cells) % cells;
                    if (cz == 0) {
                        add(column, y_cell, 0, 1);
                        add(column, y_cell, cells - 1, cells - 1);
                    } else if (cz == cells - 1) {
                        add(column, y_cell, cz - 1, cz);
                        add(column, y_cell, 0, 0);
                    } else {
                        add(column, y_cell, cz - 1, cz + 1);
                    }
                }
            }
        }
        kept.clear();
        for (int s = 0; s < ranges; ++s) {
            const std::int64_t first = range[s][0], last = range[s][1];
            for (std::int64_t m = first; m < last; ++m) {  // branch-free, so that it vectorises
                double ay = list.y[m] - py;
                const double sy = (ay * inverse_L + shift) - shift;  // round_to_integer, coordinates checked
                ay -= sy * L;
                double ax = list.x[m] - px - sy * box.offset;
                ax -= L * ((ax * inverse_L + shift) - shift);
                double az = list.z[m] - pz;
                az -= L * ((az * inverse_L + shift) - shift);
                r2[m - first] = ax * ax + ay * ay + az * az;
            }
            for (std::int64_t m = first; m < last; ++m) {
                if (!(r2[m - first] < prefilter)) continue;
                const std::int32_t j = list.sphere[m];
                if (j == i) continue;
                const Separation d = nearest_image(list.x[m] - px, list.y[m] - py, list.z[m] - pz, box);
                const double r = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
                if (r >= cutoff || r == 0.0) continue;
                kept.push_back({j, static_cast<std::int32_t>(m), d, r});
            }
        }
        // Increasing neighbour index: the order of a brute-force sum, and so its bits. (Sorted as
        // keys index × 2^32 + place, a dozen or two of them: an insertion sort.)
        keys.clear();
        for (std::size_t c = 0; c < kept.size(); ++c)
            keys.push_back(static_cast<std::uint64_t>(kept[c].j) << 32 | static_cast<std::uint64_t>(c));
        std::sort(keys.begin(), keys.end());
        for (const std::uint64_t key : keys) {
            const Candidate& c = kept[key & 0xffffffffu];
            add_y6m(c.d, c.r, out.q[k]);
            out.neighbour.push_back(c.slot);
        }
        out.begin[k + 1] = static_cast<std::int64_t>(out.neighbour.size());
    }
    return out;
}

}  // namespace

BondOrder bond_order(std::span<const double> positions, const PeriodicBox& box, double cutoff) {
    const SlotBonds bonds = slot_bonds(positions, box, cutoff);
    const CellList& list = bonds.list;
    const std::size_t n = list.sphere.size();
    BondOrder out;
    out.begin.assign(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k) out.begin[list.sphere[k] + 1] = bonds.begin[k + 1] - bonds.begin[k];
    for (std::size_t i = 0; i < n; ++i) out.begin[i + 1] += out.begin[i];
    out.index.resize(bonds.neighbour.size());
    out.q.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::int32_t i = list.sphere[k];
        out.q[i] = bonds.q[k];
        std::int64_t at = out.begin[i];
        for (std::int64_t b = bonds.begin[k]; b < bonds.begin[k + 1]; ++b)
            out.index[at++] = list.sphere[bonds.neighbour[b]];
    }
    return out;
}

std::vector<int> solid_bonds(std::span<const double> positions, const PeriodicBox& box, const SolidRule& rule) {
    SlotBonds bonds = slot_bonds(positions, box, rule.cutoff);
    const std::size_t n = bonds.q.size();
    for (Q6m& q : bonds.q) normalise_q6m(q);
    std::vector<int> solid(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
        int count = 0;
        for (std::int64_t b = bonds.begin[k]; b < bonds.begin[k + 1]; ++b)
            if (q6m_dot(bonds.q[k], bonds.q[bonds.neighbour[b]]) > rule.connection) ++count;
        solid[bonds.list.sphere[k]] = count;
    }
    return solid;
}

double solid_fraction(std::span<const double> positions, const PeriodicBox& box, const SolidRule& rule) {
    const std::vector<int> bonds = solid_bonds(positions, box, rule);
    if (bonds.empty()) return std::nan("");
    const auto solid = std::count_if(bonds.begin(), bonds.end(), [&](int b) { return b >= rule.connections; });
    return static_cast<double>(solid) / static_cast<double>(bonds.size());
}

}  // namespace common
