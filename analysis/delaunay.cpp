#include "delaunay.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cmath>
#include <set>
#include <string>
#include <tuple>

#include "run_data.hpp"

namespace analysis {

std::vector<PlaneBond> periodic_delaunay(const std::vector<double>& u, const std::vector<double>& v, double length,
                                         double shift) {
    const int n = static_cast<int>(u.size());
    if (n < 3) throw InputError("Delaunay neighbours: " + std::to_string(n) + " points in a slab; at least 3 are needed");
    // The images: the primary cell first (copy 0), then the eight around it. Rows one period up or
    // down in v are moved by ±shift, taken within half a period so that the row still covers
    // the primary cell's neighbourhood with three copies.
    const double moved = shift - length * std::nearbyint(shift / length);
    std::vector<coordT> points;
    points.reserve(static_cast<std::size_t>(18 * n));
    const int rows[] = {0, -1, 1}, columns[] = {0, -1, 1};
    for (const int row : rows)
        for (const int column : columns)
            for (int k = 0; k < n; ++k) {
                points.push_back(u[k] + column * length + row * moved);
                points.push_back(v[k] + row * length);
            }
    qhT state;
    qhT* qh = &state;
    qh_zero(qh, stderr);
    char flags[] = "qhull d Qbb Qt Qz";  // Delaunay, scaled, triangulated; Qz: a point at infinity (lattices)
    const int failed = qh_new_qhull(qh, 2, 9 * n, points.data(), False, flags, nullptr, stderr);
    std::set<std::tuple<int, int, long long, long long>> seen;
    std::vector<PlaneBond> bonds;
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
            for (int e = 0; e < 3; ++e) {
                int p = ids[e], q = ids[(e + 1) % 3];
                if (p >= 9 * n || q >= 9 * n || p < 0 || q < 0) continue;  // the point at infinity
                if (p >= n && q >= n) continue;                             // no end in the primary cell
                double du = points[2 * q] - points[2 * p], dv = points[2 * q + 1] - points[2 * p + 1];
                int a = p % n, b = q % n;
                // One key per periodic edge: ends ordered, the separation taken from the lower one.
                if (a > b || (a == b && (du < 0 || (du == 0 && dv < 0)))) {
                    std::swap(a, b);
                    du = -du;
                    dv = -dv;
                }
                const auto key = std::tuple{a, b, std::llround(du * 1e6), std::llround(dv * 1e6)};
                if (seen.insert(key).second) bonds.push_back({a, b, du, dv});
            }
        }
    }
    qh_freeqhull(qh, !qh_ALL);
    int still_long = 0, still_total = 0;
    qh_memfreeshort(qh, &still_long, &still_total);
    if (failed) throw InputError("Delaunay neighbours: Qhull could not triangulate the slab's " + std::to_string(n) + " points");
    return bonds;
}

}  // namespace analysis
