// The nearest image in the periodic cube, sheared or not: the one place it is written, for the
// engine's collisions and overlap checks, the compressed start and the analysis' bonds.
// Lees–Edwards (docs/design.md): flow along x, gradient along y; the images at y ± L are shifted
// by ± offset in x (any representative of the offset modulo L will do).
#pragma once

#include <cmath>

namespace common {

// x rounded to the nearest integer, ties to even: std::nearbyint in the default rounding mode, but
// inline (the baseline x86-64 has no rounding instruction, and a library call per pair dominated
// the analysis' neighbour search) and vectorisable: 1.5 × 2^52 added and taken away leaves no
// fraction bits. Exact for |x| < 2^51, beyond which nearbyint takes over.
inline double round_to_integer(double x) {
    constexpr double shift = 6755399441055744.0;
    return std::fabs(x) < 2251799813685248.0 ? (x + shift) - shift : std::nearbyint(x);
}

struct PeriodicBox {
    double length = 0.0;
    double offset = 0.0;
};

struct Separation {
    double x = 0.0, y = 0.0, z = 0.0;
    double y_images = 0.0;  // s: the separation crossed s boundaries in y (its x moved by −s offset)
};

// (dx, dy, dz), the difference of two positions, taken to the nearest image: first the image in y, whose Lees–Edwards
// shift moves x, then the nearest image in x and in z. Exactly antisymmetric in i, j.
inline Separation nearest_image(double dx, double dy, double dz, const PeriodicBox& box) {
    const double L = box.length;
    const double s = round_to_integer(dy / L);  // −1, 0 or 1 for spheres in the box
    dy -= s * L;
    dx -= s * box.offset;
    dx -= L * round_to_integer(dx / L);
    dz -= L * round_to_integer(dz / L);
    return {dx, dy, dz, s};
}

}  // namespace common
