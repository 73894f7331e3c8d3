// Lees–Edwards boundary in y (docs/design.md): the images at y ± L are displaced by ±Δ(t) in x and move
// with ±γ̇L in x. The offset advances in "epochs": epoch m starts when γ̇ L t = m w, with w the
// cell width, so the cell columns that face each other across the boundary change only at epoch
// starts. Writing Δ(t) = (m mod n) w + γ̇ L (t − t_m) keeps Δ and the column bookkeeping exactly
// consistent (no separate floor() of a rounded offset can disagree with the epoch). t_m is kept in
// the engine's local time (see Simulation::rebase_time) and advanced by w / (γ̇L) per epoch.
#pragma once

#include <cstdint>
#include <limits>

#include "nearest_image.hpp"
#include "vec3.hpp"

namespace edmd {

struct LeesEdwards {
    double box_length = 0.0;  // L (cubic box)
    double shear_rate = 0.0;  // γ̇
    double cell_width = 0.0;  // w = L / n
    int cells = 0;            // n cells along each edge
    std::int64_t epoch = 0;   // m
    double epoch_time = 0.0;  // t_m, the local time at which epoch m began

    bool sheared() const { return shear_rate > 0.0; }
    double image_speed() const { return shear_rate * box_length; }  // γ̇ L
    double next_epoch_time() const {
        return sheared() ? epoch_time + cell_width / image_speed() : std::numeric_limits<double>::infinity();
    }
    int column_shift() const { return static_cast<int>(epoch % cells); }  // k = m mod n
    // Δ(t) in [0, L] for t in the current epoch.
    double offset(double t) const {
        if (!sheared()) return 0.0;
        return column_shift() * cell_width + image_speed() * (t - epoch_time);
    }
    // The re-entry of a sphere that leaves through the top (side = +1) or the bottom (side = -1) face
    // at time t: it comes back through the opposite face as the image it was, y -= side L,
    // x -= side Δ(t), v_x -= side γ̇L, so its velocity relative to the local flow (Δu) is unchanged.
    // x is left for the caller to wrap into the box. Returns the offset Δ(t) it used.
    double reenter(Vec3& position, Vec3& velocity, int side, double t) const {
        const double shift = offset(t);
        position.y -= side * box_length;
        position.x -= side * shift;
        velocity.x -= side * image_speed();
        return shift;
    }
    // The box at time t for common::nearest_image, the one nearest-image rule of the project.
    common::PeriodicBox image_box(double t) const { return {box_length, offset(t)}; }
};

}  // namespace edmd
