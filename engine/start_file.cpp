#include "start_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

#include "h5file.hpp"
#include "output_file.hpp"
#include "sha256.hpp"
#include "hard_spheres.hpp"
#include "nearest_image.hpp"

namespace edmd {

namespace {

// The shortest text that reads back as the same double.
std::string text_of(double value) {
    char text[64];
    return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

// Appended piece by piece: "(" + ... trips GCC 12's false -Wrestrict (bug 105651).
std::string vector_text(double x, double y, double z) {
    std::string out = "(";
    out += text_of(x);
    out += ", ";
    out += text_of(y);
    out += ", ";
    out += text_of(z);
    out += ")";
    return out;
}

// HDF5 finds its signature at 0, 512, 1024, ... (after a user block); a file that starts with it
// but that HDF5 refuses is a damaged HDF5 file, not an XYZ file.
bool starts_like_hdf5(const std::string& path) {
    static constexpr char signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
    std::ifstream in(path, std::ios::binary);
    char head[8] = {};
    in.read(head, sizeof head);
    return in.gcount() == 8 && std::equal(head, head + 8, signature);
}

// The deepest overlap 1 − |r_ij| over every pair closer than 1 (minimum image in the cubic box),
// found in O(N) with a cell list of cells at least 1 wide and about one sphere each, so that a
// file of 10⁶ spheres at low density does not ask for 10⁸ empty cells.
struct Overlap {
    double depth = 0.0;
    int i = -1, j = -1;
    std::int64_t beyond_tolerance = 0;
};

Overlap deepest_overlap(const std::vector<Vec3>& r, double L, double tolerance) {
    const int n = static_cast<int>(r.size());
    Overlap deepest;
    auto pair = [&](int i, int j) {
        const common::Separation d = common::nearest_image(r[i].x - r[j].x, r[i].y - r[j].y, r[i].z - r[j].z, {L, 0.0});
        const double r2 = d.x * d.x + d.y * d.y + d.z * d.z;
        if (r2 >= 1.0) return;
        const double depth = 1.0 - std::sqrt(r2);
        if (depth > tolerance) ++deepest.beyond_tolerance;
        if (depth > deepest.depth) deepest = {depth, std::min(i, j), std::max(i, j), deepest.beyond_tolerance};
    };
    const double width = std::max(1.0, L / std::cbrt(static_cast<double>(n)));
    const int m = static_cast<int>(std::floor(L / width));
    if (m < 3) {  // fewer than 27 spheres: with fewer than 3 cells a side, the 27 neighbours repeat
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) pair(i, j);
        return deepest;
    }
    auto cell_of = [&](const Vec3& p) {
        int c[3];
        for (int axis = 0; axis < 3; ++axis) c[axis] = std::min(m - 1, static_cast<int>(p[axis] / L * m));
        return (static_cast<std::int64_t>(c[0]) * m + c[1]) * m + c[2];
    };
    // Spheres sorted by cell (a counting sort): cell c holds sorted[first[c] .. first[c + 1]).
    const std::int64_t cells = static_cast<std::int64_t>(m) * m * m;
    std::vector<std::int64_t> first(static_cast<std::size_t>(cells + 1), 0);
    std::vector<std::int64_t> cell(r.size());
    for (int i = 0; i < n; ++i) ++first[static_cast<std::size_t>((cell[i] = cell_of(r[i])) + 1)];
    for (std::int64_t c = 0; c < cells; ++c) first[c + 1] += first[c];
    std::vector<int> sorted(r.size());
    std::vector<std::int64_t> fill(first.begin(), first.end() - 1);
    for (int i = 0; i < n; ++i) sorted[static_cast<std::size_t>(fill[cell[i]]++)] = i;
    for (int i = 0; i < n; ++i) {
        const std::int64_t c = cell[i];
        const int cx = static_cast<int>(c / (m * m)), cy = static_cast<int>(c / m % m), cz = static_cast<int>(c % m);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    // With m >= 3 the 27 cells are distinct, so each pair is met once (as i < j).
                    const std::int64_t other =
                        ((static_cast<std::int64_t>((cx + dx + m) % m) * m + (cy + dy + m) % m) * m +
                         (cz + dz + m) % m);
                    for (std::int64_t k = first[other]; k < first[other + 1]; ++k)
                        if (sorted[k] > i) pair(i, sorted[k]);
                }
    }
    return deepest;
}

StartFrame checked(StoredFrame stored, const std::string& path, double overlap_tolerance) {
    auto fail = [&](const std::string& what) { throw ConfigError(path + ": " + what); };
    const auto& e = stored.edges;
    const std::string edges =
        vector_text(e[0], e[1], e[2]) + ", " + vector_text(e[3], e[4], e[5]) + ", " + vector_text(e[6], e[7], e[8]);
    if (e[1] != 0.0 || e[2] != 0.0 || e[3] != 0.0 || e[5] != 0.0 || e[6] != 0.0 || e[7] != 0.0)
        fail("the box is tilted (edge vectors " + edges +
             "): edsim starts in a cubic box without tilt (a sheared run's Lees-Edwards tilt cannot be continued, "
             "since a run starts at offset 0)");
    const double L = e[0];
    if (!(std::isfinite(L) && L > 0.0) || e[4] != L || e[8] != L)
        fail("the box is not cubic (edges " + text_of(e[0]) + ", " + text_of(e[4]) + ", " + text_of(e[8]) +
             "): edsim needs three equal edges");
    if (L < 3.0) fail("the box edge " + text_of(L) + " d is below 3 d, the least the engine's cell list needs");
    // Centres outside [0, L) by round-off are wrapped; farther out they are an error: a file of
    // unwrapped positions would otherwise start with its images folded in silently.
    const double slack = start_file_tolerance * L;
    for (std::size_t i = 0; i < stored.positions.size(); ++i) {
        Vec3& p = stored.positions[i];
        for (int axis = 0; axis < 3; ++axis) {
            double& c = p[axis];
            if (!std::isfinite(c)) fail("sphere " + std::to_string(i) + " has a position that is not a finite number");
            if (c >= 0.0 && c < L) continue;
            if (c < -slack || c > L + slack)
                fail("sphere " + std::to_string(i) + " at " + vector_text(p.x, p.y, p.z) +
                     " lies outside the box [0, " + text_of(L) + ") by more than round-off (" +
                     text_of(start_file_tolerance) + " L): positions must be wrapped into the box");
            c += c < 0.0 ? L : -L;
            if (!(c >= 0.0 && c < L)) c = 0.0;  // −1e-20 + L rounds to L, which is 0 again
        }
    }
    for (std::size_t i = 0; i < stored.velocities.size(); ++i) {
        const Vec3& v = stored.velocities[i];
        if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
            fail("sphere " + std::to_string(i) + " has a velocity that is not a finite number");
    }
    const Overlap overlap = deepest_overlap(stored.positions, L, overlap_tolerance);
    if (overlap.depth > overlap_tolerance)
        fail("spheres " + std::to_string(overlap.i) + " and " + std::to_string(overlap.j) +
             " (counted from 0) overlap by " + text_of(overlap.depth) +
             " d, more than [run] overlap_tolerance = " + text_of(overlap_tolerance) + " d (" +
             std::to_string(overlap.beyond_tolerance) + " pairs overlap by more)");
    return {std::move(stored.positions), std::move(stored.velocities), L};
}

// The packing fraction to write for the file's box: a stated one within the tolerance if it gives
// the file's edge exactly as cbrt(N π / (6 φ)) (a run file's own φ does), else N π / (6 L³).
// The run's box is the file's edge either way (RunConfig::start_box_length).
double packing_fraction_of_box(std::int64_t n, double L, std::optional<double> stated) {
    if (stated) {
        RunConfig probe;
        probe.particles = n;
        probe.packing_fraction = *stated;
        if (probe.box_length() == L) return *stated;
    }
    return common::packing_fraction(static_cast<double>(n), L);
}

std::string start_path(const RunConfig& config) {
    return config.start_file_path.empty() ? config.start_file : config.start_file_path;
}

std::string file_sha256(const std::string& path) {
    try {
        return common::sha256_file_hex(path);
    } catch (const std::runtime_error& e) {
        throw ConfigError(e.what());
    }
}

// The temperature of velocities at rest: Σ |v − v̄|² / (3 (N − 1)), as with_temperature_and_flow sets it.
double temperature_of_velocities(const std::vector<Vec3>& v) {
    Vec3 mean;
    for (const Vec3& u : v) mean += u;
    mean = (1.0 / static_cast<double>(v.size())) * mean;
    double sum2 = 0.0;
    for (const Vec3& u : v) {
        const Vec3 d = u - mean;
        sum2 += dot(d, d);
    }
    return sum2 / (3.0 * static_cast<double>(v.size() - 1));
}

bool is_sha256(const std::string& text) {
    return text.size() == 64 && text.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace

StartFrame read_start_frame(const std::string& path, std::int64_t frame, double overlap_tolerance) {
    try {
        common::check_input_file(path, "start file");
    } catch (const common::BadPath& e) {
        throw ConfigError(e.what());
    }
    if (H5Fis_hdf5(path.c_str()) > 0) return checked(read_h5md_frame(path, frame), path, overlap_tolerance);
    if (starts_like_hdf5(path)) throw ConfigError(path + ": an HDF5 file that HDF5 cannot open (truncated or damaged)");
    return checked(read_xyz_frame(path, frame), path, overlap_tolerance);
}

void resolve_file_start(RunConfig& config, const StatedKeys& stated, const std::string& source,
                        const std::string& folder) {
    auto fail = [&](const std::string& what) { throw ConfigError(source + ": " + what); };
    if (config.start_file.empty())
        fail("[system] start = \"file\" needs [system] start_file, the H5MD or XYZ file to start from");
    if (config.start_file.find('\0') != std::string::npos)
        fail("[system] start_file holds a NUL byte, which no path can");
    const std::string& stated_sha = config.start_file_sha256;
    if (!stated_sha.empty() && !is_sha256(stated_sha))
        fail("[system] start_file_sha256 = \"" + stated_sha.substr(0, 80) +
             "\" is not a SHA-256 (64 lowercase hexadecimal digits); leave it out and edsim fills it in");
    const std::filesystem::path given(config.start_file);
    config.start_file_path =
        given.is_absolute() || folder.empty() ? given.string() : (std::filesystem::path(folder) / given).string();
    const std::string& path = config.start_file_path;
    const std::string key = "[system] start_file: ";

    StartFrame frame;
    std::string sha;
    try {
        frame = read_start_frame(path, config.start_frame, config.overlap_tolerance);
        sha = file_sha256(path);
    } catch (const ConfigError& e) {
        fail(key + e.what());
    }
    if (!stated_sha.empty() && stated_sha != sha)
        fail(key + path + " has SHA-256 " + sha + ", not the [system] start_file_sha256 = " + stated_sha +
             " the config states: the file has changed since that config was written");
    config.start_file_sha256 = sha;

    const auto n = static_cast<std::int64_t>(frame.positions.size());
    if (n < 32 || n > 100000000)
        fail(key + path + " holds " + std::to_string(n) + " spheres; edsim runs 32 .. 100000000");
    if (stated.particles && config.particles != n)
        fail("[system] particles = " + std::to_string(config.particles) + " disagrees with start_file " + path +
             ", which holds " + std::to_string(n) + " spheres; leave particles out to take the file's");
    config.particles = n;

    const double L = frame.box_length;
    const double phi = common::packing_fraction(static_cast<double>(n), L);
    if (!(phi >= 1e-3 && phi <= 0.7))
        fail(key + path + " holds " + std::to_string(n) + " spheres in a box of edge " + text_of(L) +
             " d, a packing fraction of " + text_of(phi) + "; edsim runs [0.001, 0.7]");
    if (stated.packing_fraction && !(std::fabs(config.packing_fraction - phi) <= start_file_tolerance * phi))
        fail("[system] packing_fraction = " + text_of(config.packing_fraction) + " disagrees with start_file " + path +
             ", whose " + std::to_string(n) + " spheres in a box of edge " + text_of(L) + " d fill " + text_of(phi) +
             " (allowed relative difference " + text_of(start_file_tolerance) +
             "); leave packing_fraction out to take the file's");
    config.packing_fraction = packing_fraction_of_box(
        n, L, stated.packing_fraction ? std::optional<double>(config.packing_fraction) : std::nullopt);
    config.start_box_length = L;

    if (!frame.velocities.empty()) {
        const double T = temperature_of_velocities(frame.velocities);
        if (!(T >= 1e-6 && T <= 1e6))
            fail(key + path + " holds velocities of temperature " + text_of(T) + "; edsim starts at [1e-06, 1e+06]");
        if (stated.temperature && !(std::fabs(config.temperature - T) <= start_file_tolerance * T))
            fail("[system] temperature = " + text_of(config.temperature) +
                 " disagrees with the velocities of start_file " + path + ", whose temperature is " + text_of(T) +
                 " (allowed relative difference " + text_of(start_file_tolerance) +
                 "); a start from a file keeps its velocities as they are: leave "
                 "temperature out to take the file's");
        config.temperature = T;
    }
}

StartFrame load_file_start(const RunConfig& config) {
    const std::string path = start_path(config);
    if (config.start_file_sha256.empty())
        throw ConfigError(path + ": a file start whose config was not read by parse_config (no start_file_sha256)");
    const std::string sha = file_sha256(path);
    if (sha != config.start_file_sha256)
        throw ConfigError(path + ": the start file has changed since its config was read (SHA-256 " + sha + ", not " +
                          config.start_file_sha256 + ")");
    StartFrame frame = read_start_frame(path, config.start_frame, config.overlap_tolerance);
    const double L = config.box_length();
    if (L != frame.box_length)
        throw ConfigError(path + ": the start file's box edge " + text_of(frame.box_length) + " d is not the run's " +
                          text_of(L) + " d");
    if (config.shear_rate > 0.0)
        for (std::size_t i = 0; i < frame.velocities.size(); ++i)
            frame.velocities[i].x += config.shear_rate * (frame.positions[i].y - 0.5 * L);
    frame.box_length = L;
    return frame;
}

}  // namespace edmd
