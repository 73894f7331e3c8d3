// How far Lubachevsky–Stillinger growth gets at each rate before it jams or orders, and what a
// start costs: for each growth rate, N spheres are grown from random positions (φ0 = 0.25) to each
// target packing fraction, and the table gives the wall time, the collisions per sphere, the global
// Q6 and the ten Wolde–Frenkel solid fraction of the result (FCC: Q6 = 0.575, solid fraction 1; a
// fluid of 4000 spheres: Q6 ≈ 0.02, solid fraction ≈ 0), or "jammed" with the φ where the growth
// stalled. Usage: growth_bench N SEED RATE... (targets 0.50 … 0.64 by 0.01).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "compressed_start.hpp"
#include "order.hpp"
#include "solid_order.hpp"
#include "simulation.hpp"

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: growth_bench N SEED RATE...\n");
        return 2;
    }
    const int n = std::atoi(argv[1]);
    const unsigned long seed = std::strtoul(argv[2], nullptr, 10);
    std::printf("# N = %d, seed %lu; columns: growth_rate phi seconds collisions_per_sphere Q6 solid_fraction status\n",
                n, seed);
    for (int arg = 3; arg < argc; ++arg) {
        const double rate = std::atof(argv[arg]);
        for (int step = 0; step <= 14; ++step) {
            const double phi = 0.50 + 0.01 * step;
            const double box = std::cbrt(n * M_PI / (6.0 * phi));
            const auto started = std::chrono::steady_clock::now();
            try {
                const edmd::CompressedStart start = edmd::compressed_start(n, {box, rate, 1.0, seed, {}});
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
                std::vector<analysis::Point> points;
                std::vector<double> xyz;
                for (const auto& p : start.positions) {
                    points.push_back({p.x, p.y, p.z});
                    xyz.insert(xyz.end(), {p.x, p.y, p.z});
                }
                std::printf("%g\t%.2f\t%.3f\t%.1f\t%.4f\t%.4f\tgrown\n", rate, phi, seconds,
                            static_cast<double>(start.collisions) / n, analysis::steinhardt_q6(points, {box, 0.0}),
                            common::solid_fraction(xyz, {box, 0.0}));
            } catch (const edmd::SimulationError& e) {
                const std::string message = e.what();
                const auto at = message.find("phi = ");
                const double stalled = at == std::string::npos ? NAN : std::atof(message.c_str() + at + 6);
                std::printf("%g\t%.2f\t-\t-\t-\t-\tjammed at phi = %.4f\n", rate, phi, stalled);
                break;  // the growth path to a larger target is the same up to here: it jams too
            }
            std::fflush(stdout);
        }
    }
    return 0;
}
