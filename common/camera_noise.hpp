// A tracking camera's centroid noise without state: a standard normal number for coordinate `axis`
// of particle `id` in frame `frame`, drawn from a hash of the four with a seed (splitmix64, then
// Box–Muller). A resumed run draws the same numbers, the dynamics' random numbers are untouched,
// and edsim's virtual camera ([sample] camera_noise) and edstat track --noise draw the same ones.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace common {

inline double camera_noise(std::int64_t seed, std::int64_t frame, int id, int axis) {
    auto mix = [](std::uint64_t z) {
        z += 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    };
    const std::uint64_t key = mix(mix(mix(static_cast<std::uint64_t>(seed)) ^ static_cast<std::uint64_t>(frame)) ^
                                  (static_cast<std::uint64_t>(id) << 2 | static_cast<std::uint64_t>(axis)));
    const double u1 = (static_cast<double>(key >> 11) + 0.5) / 9007199254740992.0;  // (0, 1)
    const double u2 = static_cast<double>(mix(key) >> 11) / 9007199254740992.0;    // [0, 1)
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace common
