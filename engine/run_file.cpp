#include "run_file.hpp"

#include <cmath>

#include "h5file.hpp"
#include "output_file.hpp"
#include "sha256.hpp"
#include "solid_order.hpp"
#include "hard_spheres.hpp"

namespace edmd {

namespace h5 = common::h5;

namespace {

std::vector<double> flatten(const std::vector<Vec3>& vectors) {
    std::vector<double> out;
    out.reserve(3 * vectors.size());
    for (const Vec3& v : vectors) out.insert(out.end(), {v.x, v.y, v.z});
    return out;
}

std::vector<double> as_vector(const std::array<double, 9>& a) { return {a.begin(), a.end()}; }

// H5MD readers (MDAnalysis among them) read a "unit" attribute of particle data as a physical unit
// they must recognise; the reduced units d and tau are therefore named in this attribute instead.
constexpr const char* reduced_unit = "reduced_unit";

// An H5MD time-dependent element {step, time, value[F][...]} sampled with the positions: its step
// and time are hard links to theirs.
void write_element(hid_t group, const std::string& name, const std::vector<double>& value,
                   const std::vector<hsize_t>& dims, const std::string& unit) {
    const h5::Handle element = h5::create_group(group, name);
    h5::hard_link(element, "/particles/all/position/step", "step");
    h5::hard_link(element, "/particles/all/position/time", "time");
    h5::write(element, "value", value, dims);
    h5::set_attribute(element, reduced_unit, unit);
}

void write_particles(hid_t file, const RunResult& run) {
    // The production snapshots, then the final state (unless a snapshot fell on the last collision).
    std::vector<const Snapshot*> written;
    for (const Snapshot& s : run.frames) written.push_back(&s);
    if (written.empty() || written.back()->time < run.final.time) written.push_back(&run.final);
    const auto frames = static_cast<hsize_t>(written.size());
    const auto n = static_cast<hsize_t>(run.final.positions.size());  // the channel's free spheres: fewer than N
    const double L = run.config.box_length();
    std::vector<std::int64_t> steps;
    std::vector<double> times, positions, velocities, edges, offsets;
    std::vector<std::int32_t> images;
    for (const Snapshot* frame : written) {
        const Snapshot& s = *frame;
        steps.push_back(s.collisions);
        times.push_back(s.time);
        const auto p = flatten(s.positions), v = flatten(s.velocities);
        positions.insert(positions.end(), p.begin(), p.end());
        velocities.insert(velocities.end(), v.begin(), v.end());
        // The tilt is the offset reduced into (-L/2, L/2], as readers of triclinic boxes expect;
        // the x image absorbs the whole box lengths taken off, so that position + image * edges
        // is still the continuous trajectory (to the round-off of the unwrapped offset).
        const double tilt = s.offset > 0.5 * L ? s.offset - L : s.offset;
        const auto whole_boxes = static_cast<std::int32_t>(std::llround((s.unwrapped_offset - tilt) / L));
        for (const auto& im : s.images) images.insert(images.end(), {im[0] + whole_boxes * im[1], im[1], im[2]});
        edges.insert(edges.end(), {L, 0, 0, tilt, L, 0, 0, 0, L});
        offsets.push_back(s.offset);
    }
    const h5::Handle particles = h5::create_group(file, "particles");
    const h5::Handle all = h5::create_group(particles, "all");

    const h5::Handle position = h5::create_group(all, "position");
    h5::write(position, "step", steps, {frames});
    h5::write(position, "time", times, {frames});
    h5::write(position, "value", positions, {frames, n, 3});
    h5::set_attribute(position, reduced_unit, "d; time in tau, step in collisions");
    h5::set_attribute(position, "description",
                      "positions in the primary box; position + image * box edges is the continuous trajectory");
    write_element(all, "velocity", velocities, {frames, n, 3}, "d/tau");

    const h5::Handle image = h5::create_group(all, "image");
    h5::hard_link(image, "/particles/all/position/step", "step");
    h5::hard_link(image, "/particles/all/position/time", "time");
    h5::write(image, "value", images, {frames, n, 3});

    const h5::Handle box = h5::create_group(all, "box");
    h5::set_attribute(box, "dimension", std::vector<std::int32_t>{3});
    h5::set_attribute(box, "boundary", std::vector<std::string>{"periodic", run.channel ? "none" : "periodic", "periodic"});
    // Edges as rows (L,0,0), (tilt,L,0), (0,0,L): generic readers then see the sheared images.
    write_element(box, "edges", edges, {frames, 3, 3}, "d");

    if (run.channel) return;  // walls across y, no sliding images
    const h5::Handle lees_edwards = h5::create_group(all, "lees_edwards");
    write_element(lees_edwards, "offset", offsets, {frames}, "d");
    h5::set_attribute(lees_edwards, "description", "offset of the images at y + L, modulo L, in [0, L); the box tilt is this offset reduced into (-L/2, L/2]");
    h5::set_attribute(lees_edwards, "direction", std::vector<std::int32_t>{0});
    h5::set_attribute(lees_edwards, "normal", std::vector<std::int32_t>{1});
    h5::set_attribute(lees_edwards, "shear_rate", run.config.shear_rate);
}

// The thermo records as H5MD observables {step, time, value}, all sharing the first one's step and time.
void write_thermo(hid_t observables, const RunResult& run) {
    const h5::Handle thermo = h5::create_group(observables, "thermo");
    const auto records = static_cast<hsize_t>(run.thermo.size());
    const double L = run.config.box_length();
    const double volume = L * L * L;
    const double n = static_cast<double>(run.config.particles);
    std::vector<std::int64_t> steps;
    std::vector<double> times, temperature, energy, dissipated, work, pressure;
    const Accumulators* previous = nullptr;
    double previous_time = run.production.start_time;
    for (const ThermoRecord& r : run.thermo) {
        steps.push_back(r.collisions);
        times.push_back(r.time);
        temperature.push_back(common::temperature(r.kinetic_energy, n));
        energy.push_back(r.kinetic_energy);
        dissipated.push_back(r.sums.dissipated);
        work.push_back(shear_work(r.sums, run.config.shear_rate));
        // Pressure tensor over the interval since the previous record (kinetic + collisional).
        const double span = r.time - previous_time;
        const std::array<double, 9> kinetic = kinetic_tensor(r.sums);
        const std::array<double, 9> before = previous ? kinetic_tensor(*previous) : std::array<double, 9>{};
        for (int c = 0; c < 9; ++c) {
            double sum = kinetic[c] + r.sums.collisional[c];
            if (previous) sum -= before[c] + previous->collisional[c];
            pressure.push_back(span > 0 ? sum / (volume * span) : 0.0);
        }
        previous = &r.sums;
        previous_time = r.time;
    }
    auto series = [&](const std::string& name, const std::vector<double>& value, std::vector<hsize_t> dims,
                      const std::string& unit, const std::string& description) {
        const h5::Handle element = h5::create_group(thermo, name);
        if (name == "temperature") {
            h5::write(element, "step", steps, {records}, "collisions");
            h5::write(element, "time", times, {records}, "tau");
        } else {
            h5::hard_link(element, "/results/thermo/temperature/step", "step");
            h5::hard_link(element, "/results/thermo/temperature/time", "time");
        }
        dims.insert(dims.begin(), records);
        h5::write(element, "value", value, dims, unit);
        h5::set_attribute(element, "description", description);
    };
    series("temperature", temperature, {}, "m d^2/tau^2", "sum |du|^2 / (3 (N - 1)) at the record time");
    series("kinetic_energy", energy, {}, "m d^2/tau^2", "1/2 sum |du|^2 at the record time");
    series("energy_dissipated", dissipated, {}, "m d^2/tau^2", "energy lost in collisions since production began");
    series("shear_work", work, {}, "m d^2/tau^2", "work of the Lees-Edwards boundary since production began");
    series("pressure_tensor", pressure, {3, 3}, "m/(d tau^2)",
           "kinetic + collisional pressure tensor averaged over the interval ending at the record");
}

// The crystallisation watch as two {step, time, value} series: every record, and the record at the
// end of each production block (the last block's is the final state).
void write_solid_fraction(hid_t results, const RunResult& run) {
    const common::SolidRule rule;
    auto series = [&](const std::string& name, const std::vector<SolidFractionRecord>& records,
                      const std::string& description) {
        const h5::Handle group = h5::create_group(results, name);
        std::vector<std::int64_t> steps;
        std::vector<double> times, values;
        for (const SolidFractionRecord& r : records) {
            steps.push_back(r.collisions);
            times.push_back(r.time);
            values.push_back(r.value);
        }
        const auto count = static_cast<hsize_t>(records.size());
        h5::write(group, "step", steps, {count}, "collisions");
        h5::write(group, "time", times, {count}, "tau");
        h5::write(group, "value", values, {count}, "1");
        h5::set_attribute(group, "description", description);
        h5::set_attribute(group, "cutoff", rule.cutoff);
        h5::set_attribute(group, "connection", rule.connection);
        h5::set_attribute(group, "connections", std::vector<std::int32_t>{rule.connections});
    };
    const std::string definition =
        "fraction of solid-like spheres (ten Wolde, Ruiz-Montero & Frenkel 1996): bonds below `cutoff` d, "
        "normalised q6m vectors, a bond is solid where q6(i).q6*(j) > `connection`, a sphere solid with at "
        "least `connections` solid bonds";
    series("solid_fraction", run.solid_fraction,
           definition + "; at the start (t = 0), the start of production, every snapshot, the end of every "
                        "production block and the final state, in time order, one record per instant");
    series("solid_fraction_block", run.solid_fraction_blocks,
           definition + "; at the end of each production block (the last block's end is the final state)");
}

void write_parameters(hid_t file, const RunResult& run) {
    const h5::Handle parameters = h5::create_group(file, "parameters");
    const std::string text = config_text(run.config);
    h5::write_string(parameters, "config", text);
    h5::write_string(parameters, "config_sha256", common::sha256_hex(text));
    h5::write_scalar(parameters, "seed", static_cast<std::int64_t>(run.config.seed));
    h5::write_string(parameters, "rng", "GSL mt19937, gsl_ran_gaussian");
    h5::write_string(parameters, "engine_version", engine_version());
    h5::set_attribute(parameters, "unit_length", "d (sphere diameter)");
    h5::set_attribute(parameters, "unit_mass", "m (sphere mass)");
    h5::set_attribute(parameters, "unit_time", "tau: d sqrt(m / k_B T0) at rest, 1 / shear_rate under shear");

    const h5::Handle counters = h5::create_group(parameters, "counters");
    const Counters& c = run.counters;
    h5::write_scalar(counters, "collisions", c.collisions);
    h5::write_scalar(counters, "equilibration_collisions", run.equilibration_collisions);
    h5::write_scalar(counters, "production_collisions", run.production_collisions);
    h5::write_scalar(counters, "events", c.events);
    h5::write_scalar(counters, "stale_events", c.stale);
    h5::write_scalar(counters, "neighbour_scans", c.scans);
    h5::write_scalar(counters, "cell_crossings", c.crossings);
    h5::write_scalar(counters, "shell_exits", c.shell_exits);
    // How partners were found (the config's neighbours = "auto" decides from phi and the box).
    h5::write_string(parameters, "neighbour_search", run.neighbour_shell > 0.0 ? "lists" : "cells");
    h5::write_scalar(parameters, "neighbour_shell", run.neighbour_shell, "d");
    h5::write_scalar(counters, "boundary_shifts", c.shifts);
    h5::write_scalar(counters, "overlaps", c.overlaps);
    h5::write_scalar(counters, "max_overlap", c.max_overlap, "d");
    // The only three numbers that differ between identical runs: the wall clock.
    h5::write_scalar(counters, "wall_time", run.wall_seconds, "s");
    h5::write_scalar(counters, "collisions_per_second",
                     run.wall_seconds > 0 ? static_cast<double>(c.collisions) / run.wall_seconds : 0.0, "1/s");
    h5::write_scalar(counters, "production_wall_time", run.production_wall_seconds, "s");
    h5::write_scalar(counters, "start_wall_time", run.start_wall_seconds, "s");
    // What the correlator's rings held at the end, per sphere (deterministic: the shape, the samples
    // and the threads, since summing in the background keeps one batch more).
    h5::write_scalar(counters, "correlator_bytes_per_sphere",
                     static_cast<double>(run.correlator_bytes) / static_cast<double>(run.config.particles), "B");
    // 2 when edsim run --threads 2 summed the correlator on a second thread (the same results).
    h5::write_scalar(counters, "threads", static_cast<std::int64_t>(run.threads));
}

// The virtual camera's frames as a track table (analysis/README.md, "Track tables"): one row per
// frame and sphere, frame-major, the columns as one-dimensional datasets.
void write_camera(hid_t results, const RunResult& run) {
    const h5::Handle camera = h5::create_group(results, "camera");
    h5::set_attribute(camera, "description",
                      "the virtual camera: every sphere's continuous centre (position + image . box edges) with "
                      "Gaussian noise of [sample] camera_noise on each coordinate, and its true lab-frame velocity, "
                      "every camera_interval from the start of production; a track table (frame, particle, t, x, y, z, "
                      "vx, vy, vz) for edstat track");
    h5::set_attribute(camera, "noise", run.config.camera_noise);
    const std::size_t frames = run.camera.times.size(), n = run.camera.positions.size() / frames;
    const hsize_t rows = frames * n;
    std::vector<std::int64_t> frame(rows), particle(rows);
    std::vector<double> t(rows), columns[6];
    for (auto& c : columns) c.resize(rows);
    for (std::size_t k = 0; k < frames; ++k)
        for (std::size_t id = 0; id < n; ++id) {
            const std::size_t row = k * n + id;
            frame[row] = static_cast<std::int64_t>(k);
            particle[row] = static_cast<std::int64_t>(id);
            t[row] = run.camera.times[k];
            for (int a = 0; a < 3; ++a) {
                columns[a][row] = run.camera.positions[row][a];
                columns[3 + a][row] = run.camera.velocities[row][a];
            }
        }
    h5::write(camera, "frame", frame, {rows});
    h5::write(camera, "particle", particle, {rows});
    h5::write(camera, "t", t, {rows}, "tau");
    const char* names[6] = {"x", "y", "z", "vx", "vy", "vz"};
    for (int c = 0; c < 6; ++c) h5::write(camera, names[c], columns[c], {rows}, c < 3 ? "d" : "d/tau");
}

// The channel's scene and balances ([scene] geometry = "channel").
void write_channel(hid_t results, const RunResult& run) {
    const ChannelRecord& record = *run.channel;
    const ChannelScene& scene = record.scene;
    const h5::Handle channel = h5::create_group(results, "channel");
    h5::set_attribute(channel, "description",
                      "the experiment's channel (engine/channel.hpp): x and z periodic with edge `length`, a plate at "
                      "y = 0 carrying the fixed beads of the rough wall, a flat smooth wall at y = `width`, gravity "
                      "along x; free centres stay within [1/2, width - 1/2] in y");
    h5::write_scalar(channel, "length", scene.length, "d");
    h5::write_scalar(channel, "width", scene.width, "d");
    h5::write_scalar(channel, "gravity", scene.gravity, "d/tau^2");
    h5::write_string(channel, "rough_wall", run.config.rough_wall);
    h5::write(channel, "beads", flatten(scene.beads), {scene.beads.size(), 3}, "d");
    h5::write(channel, "kept", record.kept, {record.kept.size()});
    h5::set_attribute(channel, "kept_description", "each free sphere's index in the start's periodic box");
    const h5::Handle balance = h5::create_group(channel, "balance");
    h5::set_attribute(balance, "description",
                      "every [sample] thermo_interval of production, the sums since its start: E(t) - E(t0) = "
                      "gravity_work - dissipated and P(t) - P(t0) = N g (t - t0) e_x - bead_impulse - plate_impulse "
                      "- wall_impulse hold to round-off; bead_impulse_x / (t - t0) is the rough wall's shear force");
    const auto records = static_cast<hsize_t>(record.times.size());
    std::vector<double> dissipated, work;
    std::vector<Vec3> bead, plate, wall;
    for (const ChannelSums& s : record.sums) {
        dissipated.push_back(s.dissipated);
        work.push_back(s.gravity_work);
        bead.push_back(s.bead_impulse);
        plate.push_back(s.plate_impulse);
        wall.push_back(s.wall_impulse);
    }
    h5::write(balance, "time", record.times, {records}, "tau");
    h5::write(balance, "kinetic_energy", record.kinetic_energy, {records}, "m d^2/tau^2");
    h5::write(balance, "momentum", flatten(record.momentum), {records, 3}, "m d/tau");
    h5::write(balance, "dissipated", dissipated, {records}, "m d^2/tau^2");
    h5::write(balance, "gravity_work", work, {records}, "m d^2/tau^2");
    h5::write(balance, "bead_impulse", flatten(bead), {records, 3}, "m d/tau");
    h5::write(balance, "plate_impulse", flatten(plate), {records, 3}, "m d/tau");
    h5::write(balance, "wall_impulse", flatten(wall), {records, 3}, "m d/tau");
    h5::write_scalar(balance, "production_start", run.production_start.time, "tau");
    h5::write_scalar(balance, "production_start_kinetic_energy", run.production_start.kinetic_energy, "m d^2/tau^2");
    const Vec3 p0 = run.production_start.momentum;
    h5::write(balance, "production_start_momentum", std::vector<double>{p0.x, p0.y, p0.z}, {3}, "m d/tau");
}

void write_conservation(hid_t observables, const RunResult& run);

void write_observables(hid_t file, const RunResult& run) {
    // Not /observables: H5MD readers (MDAnalysis 2.4) take every group there to be a {step, time, value}
    // series aligned with the particle frames, and refuse the file otherwise.
    const h5::Handle observables = h5::create_group(file, "results");
    if (run.channel) {
        write_channel(observables, run);
        if (!run.camera.times.empty()) write_camera(observables, run);
        write_conservation(observables, run);
        return;
    }
    const h5::Handle production = h5::create_group(observables, "production");
    const ProductionAverages a = production_averages(run);
    const double L = run.config.box_length();
    h5::write_scalar(production, "duration", a.duration, "tau");
    h5::write_scalar(production, "collisions", run.final.collisions - run.production.start_collisions);
    h5::write_scalar(production, "temperature", a.temperature, "m d^2/tau^2");
    h5::write(production, "pressure_tensor", as_vector(a.pressure), {3, 3}, "m/(d tau^2)");
    h5::write(production, "kinetic_pressure_tensor", as_vector(a.kinetic_pressure), {3, 3}, "m/(d tau^2)");
    h5::write(production, "collisional_pressure_tensor", as_vector(a.collisional_pressure), {3, 3},
              "m/(d tau^2)");
    h5::write_scalar(production, "collision_frequency", a.collision_frequency, "1/tau");
    h5::write_scalar(production, "energy_dissipated", a.energy_dissipated, "m d^2/tau^2");
    h5::write_scalar(production, "shear_work", a.shear_work, "m d^2/tau^2");
    h5::write_scalar(production, "volume", L * L * L, "d^3");

    const CorrelationSums& sums = run.correlations;
    if (sums.lags() > 0) {
        const auto lags = static_cast<hsize_t>(sums.lags());
        const auto blocks = static_cast<hsize_t>(sums.blocks);
        std::vector<double> lag_time;
        for (const auto steps : sums.lag_steps) lag_time.push_back(static_cast<double>(steps) * run.config.interval);
        auto write_lags = [&](hid_t group) {
            h5::write(group, "lag", lag_time, {lags}, "tau");
            h5::write(group, "lag_steps", sums.lag_steps, {lags});
            h5::write(group, "origins", sums.origins, {blocks, lags});
            h5::set_attribute(group, "correlator", run.config.correlator);
            h5::set_attribute(group, "sample_interval", run.config.interval);
            h5::set_attribute(group, "particles", static_cast<double>(run.config.particles));
        };
        const h5::Handle vacf = h5::create_group(observables, "vacf");
        write_lags(vacf);
        h5::write(vacf, "sum", sums.vacf, {blocks, lags, 3, 3}, "d^2/tau^2");
        h5::set_attribute(vacf, "description",
                          "sum over particles and time origins of du_a(t0 + lag) du_b(t0), per production block; "
                          "du = v - shear_rate (y - L/2) e_x; divide by particles * origins for the mean");
        const h5::Handle msd = h5::create_group(observables, "msd");
        write_lags(msd);
        h5::write(msd, "sum", sums.msd, {blocks, lags, 3}, "d^2");
        h5::set_attribute(msd, "description",
                          "sum over particles and time origins of (D_a(t0 + lag) - D_a(t0))^2, per production block; "
                          "D_x = integral of du_x dt (affine part removed), D_y, D_z unwrapped positions");
    }

    if (!run.thermo.empty()) write_thermo(observables, run);
    write_solid_fraction(observables, run);
    if (!run.camera.times.empty()) write_camera(observables, run);
    write_conservation(observables, run);
}

void write_conservation(hid_t observables, const RunResult& run) {
    const h5::Handle conservation = h5::create_group(observables, "conservation");
    h5::set_attribute(conservation, "description", "at the start, the start of production and the end");
    const Snapshot* points[3] = {&run.initial, &run.production_start, &run.final};
    std::vector<double> time, energy, momentum, fluctuating;
    for (const Snapshot* s : points) {
        time.push_back(s->time);
        energy.push_back(s->kinetic_energy);
        momentum.insert(momentum.end(), {s->momentum.x, s->momentum.y, s->momentum.z});
        fluctuating.insert(fluctuating.end(),
                           {s->fluctuating_momentum.x, s->fluctuating_momentum.y, s->fluctuating_momentum.z});
    }
    h5::write(conservation, "time", time, {3}, "tau");
    h5::write(conservation, "kinetic_energy", energy, {3}, "m d^2/tau^2");
    h5::write(conservation, "momentum", momentum, {3, 3}, "m d/tau");
    h5::write(conservation, "fluctuating_momentum", fluctuating, {3, 3}, "m d/tau");
}

}  // namespace

void write_run_file(const std::string& path, const RunResult& run) {
    std::string image;
    {
        const h5::Handle file = h5::create_memory_file(path);
        const h5::Handle h5md = h5::create_group(file, "h5md");
        h5::set_attribute(h5md, "version", std::vector<std::int32_t>{1, 0});
        const h5::Handle author = h5::create_group(h5md, "author");
        h5::set_attribute(author, "name", "edsim user");
        const h5::Handle creator = h5::create_group(h5md, "creator");
        h5::set_attribute(creator, "name", "edsim");
        h5::set_attribute(creator, "version", engine_version());
        const h5::Handle modules = h5::create_group(h5md, "modules");
        if (!run.channel) {
            const h5::Handle lees_edwards = h5::create_group(modules, "lees_edwards");
            h5::set_attribute(lees_edwards, "version", std::vector<std::int32_t>{0, 1});
        }
        write_particles(file, run);
        write_parameters(file, run);
        write_observables(file, run);
        image = h5::file_image(file);
    }
    common::write_file_atomically(path, image);
}

}  // namespace edmd
