#include "delaunay.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <tuple>

#include "run_data.hpp"

namespace analysis {

namespace {

// A periodic edge: its ends (a <= b) and the image of b it joins, in periods along u (column)
// and v (row) from a's.
using BondKey = std::tuple<int, int, int, int>;

// Whether the circle through three points lies inside the square [-margin, length + margin]^2 (or,
// with `only_u`, the strip of those u).
bool circumcircle_inside(const coordT* a, const coordT* b, const coordT* c, double length, double margin, bool only_u) {
    const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    const double d = 2.0 * (bx * cy - by * cx);
    if (d == 0.0) return false;
    const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    const double x = a[0] + (cy * b2 - by * c2) / d, y = a[1] + (bx * c2 - cx * b2) / d;
    const double r = std::hypot(x - a[0], y - a[1]);
    return x - r >= -margin && x + r <= length + margin && (only_u || (y - r >= -margin && y + r <= length + margin));
}

// The periodic bonds from a triangulation of the points with those of their eight images that lie
// within `margin` of the primary cell [0, length)^2 (all of them for an infinite margin). A
// triangle of that triangulation whose circumcircle lies inside the covered square is empty of
// every image, covered or not, so it is a triangle of the full periodic plane; when every
// triangle at a primary point is such, the primary points' bonds are exactly the full plane's.
// Returns false (and no bonds) when one is not, so that the caller widens the margin.
// `periods`: 2 = periodic in u and v; 1 = in u only (v open: no rows of images, and only the
// circumcircles' extent in u is checked); 0 = open (the points alone, every edge).
bool bonds_within(const std::vector<double>& u, const std::vector<double>& v, double length, double moved,
                  double margin, std::map<BondKey, PlaneBond>& bonds, int periods = 2) {
    const int n = static_cast<int>(u.size());
    // The primary cell first (copy 0), then the eight around it. Rows one period up or down in v
    // are moved by the Lees–Edwards shift, taken within half a period so that with three copies a
    // row still covers [-length / 2, 3 length / 2] around the primary cell.
    std::vector<coordT> points;
    std::vector<int> origin, image_column, image_row;
    points.reserve(static_cast<std::size_t>(18 * n));
    const int rows[] = {0, -1, 1}, columns[] = {0, -1, 1};
    const int row_count = periods == 2 ? 3 : 1, column_count = periods >= 1 ? 3 : 1;
    for (const int row : std::span(rows, row_count))
        for (const int column : std::span(columns, column_count))
            for (int k = 0; k < n; ++k) {
                const double x = u[k] + column * length + row * moved, y = v[k] + row * length;
                if ((row != 0 || column != 0) &&
                    (x < -margin || x > length + margin || (periods == 2 && (y < -margin || y > length + margin))))
                    continue;
                points.push_back(x);
                points.push_back(y);
                origin.push_back(k);
                image_column.push_back(column);
                image_row.push_back(row);
            }
    const int total = static_cast<int>(origin.size());
    qhT state;
    qhT* qh = &state;
    qh_zero(qh, stderr);
    char flags[] = "qhull d Qbb Qt Qz";  // Delaunay, scaled, triangulated; Qz: a point at infinity (lattices)
    const int failed = qh_new_qhull(qh, 2, total, points.data(), False, flags, nullptr, stderr);
    bool complete = true;
    if (!failed) {
        facetT* facet;
        vertexT *vertex, **vertexp;
        FORALLfacets {
            if (facet->upperdelaunay) continue;
            int ids[3], count = 0;
            FOREACHvertex_(facet->vertices) {
                if (count < 3) ids[count] = qh_pointid(qh, vertex->point);
                ++count;
            }
            if (count != 3) continue;
            bool at_primary = false, finite = true;
            for (const int id : ids) {
                finite = finite && id >= 0 && id < total;  // not Qz's point at infinity
                at_primary = at_primary || (id >= 0 && id < n);
            }
            if (!at_primary) continue;
            if (periods > 0 && std::isfinite(margin) &&
                (!finite || !circumcircle_inside(&points[2 * ids[0]], &points[2 * ids[1]], &points[2 * ids[2]], length,
                                                 margin, periods == 1))) {
                complete = false;
                break;
            }
            for (int e = 0; e < 3; ++e) {
                const int p = ids[e], q = ids[(e + 1) % 3];
                if (p < 0 || q < 0 || p >= total || q >= total) continue;  // the point at infinity
                if (p >= n && q >= n) continue;                            // no end in the primary cell
                int a = origin[p], b = origin[q];
                int column = image_column[q] - image_column[p], row = image_row[q] - image_row[p];
                // One key per periodic edge: ends ordered, the image counted from the lower one.
                if (a > b || (a == b && (row < 0 || (row == 0 && column < 0)))) {
                    std::swap(a, b);
                    column = -column;
                    row = -row;
                }
                // The separation from the key alone, so that it is the same bits whichever pair of
                // copies Qhull found the edge between.
                const double du = (u[b] - u[a]) + column * length + row * moved, dv = (v[b] - v[a]) + row * length;
                bonds.emplace(BondKey{a, b, column, row}, PlaneBond{a, b, du, dv});
            }
        }
    }
    qh_freeqhull(qh, !qh_ALL);
    int still_long = 0, still_total = 0;
    qh_memfreeshort(qh, &still_long, &still_total);
    if (failed) throw InputError("Delaunay neighbours: Qhull could not triangulate the slab's " + std::to_string(n) + " points");
    if (!complete) bonds.clear();
    return complete;
}

}  // namespace

std::vector<PlaneBond> periodic_delaunay(const std::vector<double>& u, const std::vector<double>& v, double length,
                                         double shift, double image_margin) {
    const int n = static_cast<int>(u.size());
    if (n < 3) throw InputError("Delaunay neighbours: " + std::to_string(n) + " points in a slab; at least 3 are needed");
    const double moved = shift - length * std::nearbyint(shift / length);
    // A slab with an empty circle wider than the margin allows is done again with every image.
    std::map<BondKey, PlaneBond> bonds;
    if (!bonds_within(u, v, length, moved, std::min(image_margin, 0.5 * length), bonds))
        bonds_within(u, v, length, moved, INFINITY, bonds);
    std::vector<PlaneBond> out;
    out.reserve(bonds.size());
    for (const auto& [key, bond] : bonds) out.push_back(bond);
    return out;
}

std::vector<PlaneBond> strip_delaunay(const std::vector<double>& u, const std::vector<double>& v, double length,
                                      double image_margin) {
    const int n = static_cast<int>(u.size());
    if (n < 3) throw InputError("Delaunay neighbours: " + std::to_string(n) + " points in a slab; at least 3 are needed");
    // Points on one line (a hand-made track, a single file of spheres) have no triangulation, and
    // no planar order: no bonds, without asking Qhull (which would complain on the terminal).
    bool on_a_line = true;
    for (int k = 2; k < n && on_a_line; ++k) {
        const double cross = (u[1] - u[0]) * (v[k] - v[0]) - (v[1] - v[0]) * (u[k] - u[0]);
        on_a_line = std::fabs(cross) <= 1e-12 * (1.0 + std::fabs(u[k] - u[0]) + std::fabs(v[k] - v[0]));
    }
    if (on_a_line && length <= 0.0) return {};
    std::map<BondKey, PlaneBond> bonds;
    if (length <= 0.0) {
        bonds_within(u, v, 0.0, 0.0, INFINITY, bonds, 0);
    } else if (!bonds_within(u, v, length, 0.0, std::min(image_margin, 0.5 * length), bonds, 1)) {
        bonds_within(u, v, length, 0.0, INFINITY, bonds, 1);
    }
    std::vector<PlaneBond> out;
    out.reserve(bonds.size());
    for (const auto& [key, bond] : bonds) out.push_back(bond);
    return out;
}

}  // namespace analysis
