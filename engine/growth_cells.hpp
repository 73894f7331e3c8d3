// The compressed start's cell grid (compressed_start.cpp): fixed-capacity cells of sphere indices,
// and the ordering of spheres by cell that keeps neighbours in space near in memory. Internal to
// the compressed start; apart from it only to keep each file to one job.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "dynamics.hpp"
#include "vec3.hpp"

namespace edmd::growth {

// A periodic grid of n³ cubic cells of width w ≥ 1 d, each a fixed-capacity array of sphere
// indices led by its count (one record per cell, so a scan reads one place per cell). Two spheres
// closer than one diameter lie in the same or adjacent cells, so a sphere's partners are in the
// (up to) 27 cells around its own.
class CellGrid {
public:
    // `smallest_diameter` sets the capacity: no more spheres of that diameter fit in a cell than
    // Kepler's density π/√18 allows in the cube one diameter larger.
    CellGrid(double box, double smallest_diameter, int spheres) : box_(box) {
        n_ = std::max(1, static_cast<int>(std::floor(box / (1.0 + 1e-6))));
        width_ = box / n_;
        const double cube = width_ + smallest_diameter;
        capacity_ = static_cast<int>(std::floor(M_PI / std::sqrt(18.0) * cube * cube * cube /
                                                (M_PI / 6.0 * std::pow(smallest_diameter, 3)))) + 1;
        const std::size_t cells = static_cast<std::size_t>(n_) * n_ * n_;
        records_.assign(cells * (capacity_ + 1), 0);
        slot_of_.assign(static_cast<std::size_t>(spheres), -1);
    }

    int per_side() const { return n_; }
    double width() const { return width_; }
    int cell_at(const std::array<int, 3>& c) const { return (c[2] * n_ + c[1]) * n_ + c[0]; }
    std::array<int, 3> coordinates_of(int cell) const { return {cell % n_, (cell / n_) % n_, cell / (n_ * n_)}; }
    int cell_of(const Vec3& r) const {
        std::array<int, 3> c{};
        for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(r[a] / width_)), 0, n_ - 1);
        return cell_at(c);
    }

    void clear() { std::fill(records_.begin(), records_.end(), 0); }

    void insert(int sphere, int cell) {
        int* record = record_of(cell);
        const int k = record[0]++;
        if (k >= capacity_) throw SimulationError("compressed start: a cell holds more spheres than fit without overlap");
        record[1 + k] = sphere;
        slot_of_[sphere] = k;
    }
    void remove(int sphere, int cell) {  // the last sphere of the cell takes the freed slot
        int* record = record_of(cell);
        const int last = record[record[0]--];
        record[1 + slot_of_[sphere]] = last;
        slot_of_[last] = slot_of_[sphere];
    }

    // Calls visit(j, shift) for every sphere j in the cells around `cell`, its own included, with
    // the shift (0 or ±L per axis) that takes j's position to the image next to `cell`. With fewer
    // than 3 cells per side a cell neighbours another on both sides, and no single shift is the
    // nearest image: there `shift` is nan and the caller takes the nearest image itself.
    template <typename Visit>
    void for_each_near(int cell, Visit&& visit) const {
        static const std::vector<int> all{-1, 0, 1}, two{-1, 0}, one{0};
        const std::vector<int>& around = n_ >= 3 ? all : n_ == 2 ? two : one;
        visit_block(coordinates_of(cell), {&around, &around, &around}, visit);
    }

    // The same for the 9 cells that a sphere entering `cell` through a face normal to `axis`
    // (moving upwards when `up`) newly has around it: the layer beyond `cell` along `axis`.
    // Needs at least 4 cells per side, so that the layer was not around the sphere before.
    template <typename Visit>
    void for_each_in_new_layer(int cell, int axis, bool up, Visit&& visit) const {
        static const std::vector<int> all{-1, 0, 1}, below{-1}, above{1};
        std::array<const std::vector<int>*, 3> offsets{&all, &all, &all};
        offsets[axis] = up ? &above : &below;
        visit_block(coordinates_of(cell), offsets, visit);
    }

    // Prefetches the records of the 27 cells around `cell` (hints only: nothing is read).
    void prefetch_near(int cell) const {
        const auto c = coordinates_of(cell);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    __builtin_prefetch(record_of(cell_at({(c[0] + dx + n_) % n_, (c[1] + dy + n_) % n_, (c[2] + dz + n_) % n_})));
    }

private:
    int* record_of(int cell) { return &records_[static_cast<std::size_t>(cell) * (capacity_ + 1)]; }
    const int* record_of(int cell) const { return &records_[static_cast<std::size_t>(cell) * (capacity_ + 1)]; }

    // The cells c + (dx, dy, dz) for the offsets of each axis, x fastest.
    template <typename Visit>
    void visit_block(const std::array<int, 3>& c, const std::array<const std::vector<int>*, 3>& offsets,
                     Visit& visit) const {
        const bool shifts = n_ >= 3;
        std::array<std::array<int, 3>, 3> index{};
        std::array<std::array<double, 3>, 3> shift{};
        for (int a = 0; a < 3; ++a)
            for (std::size_t k = 0; k < offsets[a]->size(); ++k) {
                const int raw = c[a] + (*offsets[a])[k];
                index[a][k] = (raw + n_) % n_;
                shift[a][k] = !shifts ? std::numeric_limits<double>::quiet_NaN() : raw < 0 ? -box_ : raw >= n_ ? box_ : 0.0;
            }
        for (std::size_t kz = 0; kz < offsets[2]->size(); ++kz)
            for (std::size_t ky = 0; ky < offsets[1]->size(); ++ky)
                for (std::size_t kx = 0; kx < offsets[0]->size(); ++kx) {
                    const int* record = record_of((index[2][kz] * n_ + index[1][ky]) * n_ + index[0][kx]);
                    const Vec3 image{shift[0][kx], shift[1][ky], shift[2][kz]};
                    for (int k = 1; k <= record[0]; ++k) visit(record[k], image);
                }
    }

    double box_, width_;
    int n_, capacity_;
    std::vector<int> records_, slot_of_;
};

// Where each item goes when items are ordered by cell (cells in index order, items within a cell
// in their old order): a counting sort, so that spheres near in space are near in memory.
inline std::vector<std::size_t> places_in_cell_order(const std::vector<int>& cell_of_item, const CellGrid& grid) {
    const std::size_t cells = static_cast<std::size_t>(grid.per_side()) * grid.per_side() * grid.per_side();
    std::vector<std::size_t> start(cells + 1, 0);
    for (const int c : cell_of_item) ++start[static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    std::vector<std::size_t> place(cell_of_item.size());
    for (std::size_t i = 0; i < cell_of_item.size(); ++i) place[i] = start[static_cast<std::size_t>(cell_of_item[i])]++;
    return place;
}

inline std::vector<Vec3> sorted_by_cell(const std::vector<Vec3>& positions, const CellGrid& grid) {
    std::vector<int> cell(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) cell[i] = grid.cell_of(positions[i]);
    const std::vector<std::size_t> place = places_in_cell_order(cell, grid);
    std::vector<Vec3> out(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) out[place[i]] = positions[i];
    return out;
}

}  // namespace edmd::growth
