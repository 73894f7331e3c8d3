#include "run_data.hpp"

#include <algorithm>

#include "h5file.hpp"
#include "output_file.hpp"

namespace analysis {

namespace h5 = common::h5;

namespace {

// Opens `path` read-only and checks it is an edsim run file (an H5MD root and a stored config).
h5::Handle open_run_file(const std::string& path) {
    try {
        common::check_input_file(path, "run file");
    } catch (const common::BadPath& e) {
        throw InputError(e.what());
    }
    h5::Handle file;
    try {
        file = h5::open_file(path);
    } catch (const h5::Error&) {
        throw InputError(path + ": not an HDF5 file (or a truncated one)");
    }
    if (!h5::exists(file, "/h5md") || !h5::exists(file, "/parameters/config"))
        throw InputError(path + ": not an edsim run file (no /h5md or /parameters/config)");
    return file;
}

StatePoint read_state_point(hid_t file, const std::string& path) {
    return parse_state_point(h5::read_string(file, "/parameters/config"), path);
}

// The one value of a scalar dataset; InputError when the dataset is empty.
double read_scalar(hid_t file, const std::string& name, const std::string& path) {
    const std::vector<double> values = h5::read_doubles(file, name);
    if (values.size() != 1) throw InputError(path + ": " + name + " holds " + std::to_string(values.size()) + " values, not 1");
    return values.front();
}

std::int64_t read_integer(hid_t file, const std::string& name, const std::string& path) {
    const std::vector<std::int64_t> values = h5::read_int64s(file, name);
    if (values.size() != 1) throw InputError(path + ": " + name + " holds " + std::to_string(values.size()) + " values, not 1");
    return values.front();
}

Correlations read_correlations(hid_t file, const std::string& group_name, int components, const std::string& path) {
    const std::string where = path + ": /results/" + group_name;
    if (!h5::exists(file, "/results/" + group_name))
        throw InputError(where + " is missing (was the run made with [sample] correlator = \"off\"?)");
    const h5::Handle group = h5::open_group(file, "/results/" + group_name);
    Correlations c;
    c.components = components;
    c.lag = h5::read_doubles(group, "lag");
    c.lag_steps = h5::read_int64s(group, "lag_steps");
    if (c.lag.empty()) throw InputError(where + "/lag is empty");
    if (c.lag_steps.size() != c.lag.size()) throw InputError(where + "/lag_steps does not match /lag");
    std::vector<hsize_t> dims;
    c.origins = h5::read_int64s(group, "origins", &dims);
    if (dims.size() != 2 || dims[1] != c.lag.size()) throw InputError(where + "/origins has the wrong shape");
    if (dims[0] == 0) throw InputError(where + "/origins holds no production blocks");
    c.blocks = static_cast<int>(dims[0]);
    c.sum = h5::read_doubles(group, "sum");
    if (c.sum.size() != c.origins.size() * static_cast<std::size_t>(components))
        throw InputError(where + "/sum has the wrong shape");
    return c;
}

// Positions or velocities [F][N][3] with F ≥ 1 and N the run's particle count.
std::vector<double> read_frame_series(hid_t file, const std::string& name, const StatePoint& state,
                                      const std::string& path, std::vector<hsize_t>& dims) {
    const std::vector<double> values = h5::read_doubles(file, name, &dims);
    if (dims.size() != 3 || dims[2] != 3) throw InputError(path + ": " + name + " is not [F][N][3]");
    if (dims[0] == 0) throw InputError(path + ": " + name + " holds no snapshot frames");
    if (dims[1] != static_cast<hsize_t>(state.particles))
        throw InputError(path + ": " + name + " holds " + std::to_string(dims[1]) + " spheres, the config " +
                         std::to_string(state.particles));
    return values;
}

// The box edge vectors of every frame, rows (L, 0, 0), (offset, L, 0), (0, 0, L): 9 values a frame.
std::vector<double> read_box_edges(hid_t file, std::size_t frames, const std::string& path) {
    const std::string name = "/particles/all/box/edges/value";
    std::vector<double> edges = h5::read_doubles(file, name);
    if (edges.size() != 9 * frames)
        throw InputError(path + ": " + name + " holds " + std::to_string(edges.size()) + " values, not 9 per frame for " +
                         std::to_string(frames) + " frames");
    for (std::size_t f = 0; f < frames; ++f)
        if (!(edges[9 * f] > 0.0)) throw InputError(path + ": " + name + " has a box edge that is not positive");
    return edges;
}

// The crystallisation watch's records, when the file has them: step, time and value of one
// length, at least one record.
SolidFractionSeries read_solid_fraction(hid_t file, const std::string& path) {
    SolidFractionSeries series;
    series.production_start = read_integer(file, "/parameters/counters/equilibration_collisions", path);
    if (!h5::exists(file, "/results/solid_fraction")) return series;
    series.present = true;
    const std::string where = path + ": /results/solid_fraction";
    series.step = h5::read_int64s(file, "/results/solid_fraction/step");
    series.time = h5::read_doubles(file, "/results/solid_fraction/time");
    series.value = h5::read_doubles(file, "/results/solid_fraction/value");
    if (series.time.empty()) throw InputError(where + "/time holds no records");
    if (series.step.size() != series.time.size()) throw InputError(where + "/step does not match its time");
    if (series.value.size() != series.time.size()) throw InputError(where + "/value does not match its time");
    return series;
}

RunTotals read_totals(hid_t file, const StatePoint& state, const std::string& path) {
    RunTotals t;
    const auto pressure = h5::read_doubles(file, "/results/production/pressure_tensor");
    if (pressure.size() != 9) throw InputError(path + ": /results/production/pressure_tensor is not 3x3");
    std::copy(pressure.begin(), pressure.end(), t.pressure);
    if (h5::exists(file, "/results/thermo/pressure_tensor")) {
        const auto series = h5::read_doubles(file, "/results/thermo/pressure_tensor/value");
        constexpr std::size_t batches = 10;
        const std::size_t records = series.size() / 9, per_batch = records / batches;
        if (per_batch >= 1) {
            const std::size_t skipped = records - per_batch * batches;  // the first few, nearest the equilibration
            double means[batches] = {}, mean = 0.0, spread = 0.0;
            for (std::size_t b = 0; b < batches; ++b) {
                for (std::size_t k = 0; k < per_batch; ++k) means[b] += series[9 * (skipped + b * per_batch + k) + 1];
                means[b] /= static_cast<double>(per_batch);
                mean += means[b] / batches;
            }
            for (const double m : means) spread += (m - mean) * (m - mean);
            t.pressure_xy_error = std::sqrt(spread / (batches - 1) / batches);
        }
    }
    t.collision_frequency = read_scalar(file, "/results/production/collision_frequency", path);
    t.overlaps = read_integer(file, "/parameters/counters/overlaps", path);
    t.max_overlap = read_scalar(file, "/parameters/counters/max_overlap", path);
    t.wall_seconds = read_scalar(file, "/parameters/counters/wall_time", path);
    t.collisions_per_second = read_scalar(file, "/parameters/counters/collisions_per_second", path);
    std::vector<hsize_t> dims, velocity_dims;
    const auto positions = read_frame_series(file, "/particles/all/position/value", state, path, dims);
    const auto velocities = read_frame_series(file, "/particles/all/velocity/value", state, path, velocity_dims);
    if (velocity_dims != dims) throw InputError(path + ": /particles/all/velocity/value does not match the positions");
    const std::ptrdiff_t frame = static_cast<std::ptrdiff_t>(dims[1] * 3);
    t.final_positions.assign(positions.end() - frame, positions.end());
    t.final_velocities.assign(velocities.end() - frame, velocities.end());
    const auto edges = read_box_edges(file, dims[0], path);
    t.box_length = edges[edges.size() - 9];
    t.final_offset = edges[edges.size() - 6];  // row (offset, L, 0) of the last frame
    t.solid_fraction = read_solid_fraction(file, path);
    if (h5::exists(file, "/results/solid_fraction_block"))
        t.block_end_time = h5::read_doubles(file, "/results/solid_fraction_block/time");
    return t;
}

// Opens the run file and fills a `Result` (whose path it sets) by read(file, result); an HDF5
// failure on the way is an InputError naming the file.
template <typename Result, typename Read>
Result read_run_file(const std::string& path, Read read) {
    const h5::Handle file = open_run_file(path);
    Result out;
    out.path = path;
    try {
        read(static_cast<hid_t>(file), out);
    } catch (const h5::Error& e) {
        throw InputError(path + ": " + e.what());
    }
    return out;
}

}  // namespace

RunData read_run(const std::string& path, bool need_vacf, bool need_msd) {
    return read_run_file<RunData>(path, [&](hid_t file, RunData& run) {
        run.state = read_state_point(file, path);
        run.temperature = read_scalar(file, "/results/production/temperature", path);
        run.config_sha256 = h5::read_string(file, "/parameters/config_sha256");
        if (need_vacf) run.vacf = read_correlations(file, "vacf", 9, path);
        if (need_msd || h5::exists(file, "/results/msd")) run.msd = read_correlations(file, "msd", 3, path);
        run.totals = read_totals(file, run.state, path);
    });
}

RunParameters read_parameters(const std::string& path) {
    return read_run_file<RunParameters>(path, [&](hid_t file, RunParameters& run) {
        const std::string config = h5::read_string(file, "/parameters/config");
        run.state = parse_state_point(config, path);
        run.protocol = parse_run_protocol(config, path);
        const std::vector<double> edges = h5::read_doubles_row(file, "/particles/all/box/edges/value", 0);  // the first frame's
        if (edges.size() < 9 || !(edges[0] > 0.0))
            throw InputError(path + ": /particles/all/box/edges/value holds no positive box edge");
        run.box_length = edges[0];
    });
}

Frames read_frames(const std::string& path) {
    return read_run_file<Frames>(path, [&](hid_t file, Frames& frames) {
        frames.state = read_state_point(file, path);
        std::vector<hsize_t> dims;
        const auto positions = read_frame_series(file, "/particles/all/position/value", frames.state, path, dims);
        const std::size_t frame = dims[1] * 3;
        for (std::size_t f = 0; f < dims[0]; ++f)
            frames.positions.emplace_back(positions.begin() + static_cast<std::ptrdiff_t>(f * frame),
                                          positions.begin() + static_cast<std::ptrdiff_t>((f + 1) * frame));
        const auto edges = read_box_edges(file, dims[0], path);
        for (std::size_t f = 0; f < dims[0]; ++f) frames.offsets.push_back(edges[9 * f + 3]);
        frames.steps = h5::read_int64s(file, "/particles/all/position/step");
        frames.times = h5::read_doubles(file, "/particles/all/position/time");
        if (frames.steps.size() != dims[0] || frames.times.size() != dims[0])
            throw InputError(path + ": /particles/all/position/step or time does not match the frames");
        frames.box_length = edges[0];
    });
}

}  // namespace analysis
