// A start frame from an H5MD file (de Buyl, Colberg, Höfling 2014): an edsim run file's snapshot
// or any H5MD file with particles/<group>/position and particles/<group>/box/edges. An element is
// either time-dependent (a group {step, time, value[F][...]}) or fixed in time (a plain dataset);
// velocities and box edges are taken at the positions' frame.
#include <cstdio>
#include <optional>

#include "h5file.hpp"
#include "start_file.hpp"

namespace edmd {

namespace h5 = common::h5;

namespace {

// An H5MD element and how many frames it holds.
struct Element {
    std::string name;                 // for messages: particles/all/position
    std::string value;                // the dataset holding the values
    bool timed = false;               // time-dependent: value[F][...]
    hsize_t frames = 1;               // F (1 when fixed in time)
    std::vector<hsize_t> shape;       // one frame's shape
    std::vector<std::int64_t> steps;  // value of `step` per frame, when stored as such
};

std::optional<Element> find_element(hid_t file, const std::string& name) {
    Element e;
    e.name = name;
    if (h5::is_dataset(file, name)) {
        e.value = name;
        e.shape = h5::shape(file, name);
        return e;
    }
    if (!h5::is_group(file, name)) return std::nullopt;
    e.value = name + "/value";
    if (!h5::is_dataset(file, e.value))
        throw h5::Error(name + " is a time-dependent element without its dataset " + e.value);
    e.timed = true;
    e.shape = h5::shape(file, e.value);
    if (e.shape.empty() || e.shape[0] == 0) throw h5::Error(e.value + " holds no frames");
    e.frames = e.shape[0];
    e.shape.erase(e.shape.begin());
    // H5MD allows `step` as a scalar (a fixed sampling interval); only a list names each frame.
    if (h5::is_dataset(file, name + "/step") && h5::shape(file, name + "/step") == std::vector<hsize_t>{e.frames})
        e.steps = h5::read_int64s(file, name + "/step");
    return e;
}

std::string shape_text(const std::vector<hsize_t>& shape) {
    std::string out;
    for (const hsize_t d : shape) out += "[" + std::to_string(d) + "]";
    return out.empty() ? "a scalar" : out;
}

// The row of `e` that belongs to frame `row` of the positions: the same step when both list their
// steps, else the same index when both have as many frames; a fixed element holds one row for all.
hsize_t matching_row(const Element& e, const Element& position, hsize_t row) {
    if (!e.timed) return 0;
    if (!e.steps.empty() && !position.steps.empty()) {
        for (hsize_t k = 0; k < e.frames; ++k)
            if (e.steps[k] == position.steps[row]) return k;
        throw h5::Error(e.name + " has no frame at step " + std::to_string(position.steps[row]) +
                        ", the step of the positions' frame " + std::to_string(row));
    }
    if (e.frames == position.frames) return row;
    throw h5::Error(e.name + " holds " + std::to_string(e.frames) + " frames and the positions " +
                    std::to_string(position.frames) + ", and their steps do not say which belong together");
}

std::vector<double> read_row(hid_t file, const Element& e, hsize_t row) {
    return e.timed ? h5::read_doubles_row(file, e.value, row) : h5::read_doubles(file, e.value);
}

std::vector<Vec3> as_vectors(const std::vector<double>& values) {
    std::vector<Vec3> out(values.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
    return out;
}

// The particle group: the only one, or "all" (as edsim and most writers name it) among several.
std::string particle_group(hid_t file) {
    std::vector<std::string> groups;
    for (const std::string& name : h5::children(file, "particles"))
        if (h5::is_group(file, "particles/" + name)) groups.push_back(name);
    if (groups.size() == 1) return groups.front();
    for (const std::string& name : groups)
        if (name == "all") return name;
    if (groups.empty()) throw h5::Error("/particles holds no particle group");
    std::string names;
    for (const std::string& name : groups) names += (names.empty() ? "" : ", ") + name;
    throw h5::Error("/particles holds several particle groups (" + names +
                    ") and none named all: edsim starts from one group of identical spheres");
}

StoredFrame read_frame(hid_t file, std::int64_t frame) {
    if (!h5::is_group(file, "particles"))
        throw h5::Error("an HDF5 file without the H5MD group /particles: neither an edsim run file nor H5MD");
    const std::string group = "particles/" + particle_group(file);

    const std::optional<Element> position = find_element(file, group + "/position");
    if (!position) throw h5::Error(group + "/position is missing");
    if (position->shape.size() != 2 || position->shape[1] != 3 || position->shape[0] == 0)
        throw h5::Error(position->value + " is " + shape_text(position->shape) + " a frame, not [N][3] with N >= 1");
    const auto frames = static_cast<std::int64_t>(position->frames);
    if (frame < -frames || frame >= frames)
        throw h5::Error("[system] start_frame = " + std::to_string(frame) + " is not among its " +
                        std::to_string(frames) + " frames (0 .. " + std::to_string(frames - 1) + ", or -" +
                        std::to_string(frames) + " .. -1 counted from the end)");
    const auto row = static_cast<hsize_t>(frame < 0 ? frames + frame : frame);

    // A sheared edsim run: its images sit offset by Δ(t) and its velocities carry the mean flow,
    // while a run starts at offset 0 from velocities at rest.
    const std::string lees_edwards = group + "/lees_edwards";
    if (h5::is_group(file, lees_edwards)) {
        const h5::Handle le = h5::open_group(file, lees_edwards);
        if (h5::has_attribute(le, "shear_rate")) {
            const std::vector<double> rate = h5::read_doubles_attribute(le, "shear_rate");
            if (!rate.empty() && rate.front() != 0.0) {
                char text[64];
                std::snprintf(text, sizeof text, "%.17g", rate.front());
                throw h5::Error("holds a sheared run (" + lees_edwards + " shear_rate = " + text +
                                "): its images are offset by the Lees-Edwards shift and its velocities carry the "
                                "mean flow, and a start begins at offset 0 from velocities at rest; start from a "
                                "frame of a run at rest");
            }
        }
    }

    StoredFrame stored;
    stored.positions = as_vectors(read_row(file, *position, row));
    const hsize_t n = position->shape[0];

    if (const std::optional<Element> velocity = find_element(file, group + "/velocity")) {
        if (velocity->shape != std::vector<hsize_t>{n, 3})
            throw h5::Error(velocity->value + " is " + shape_text(velocity->shape) +
                            " a frame where the positions are [" + std::to_string(n) + "][3]");
        stored.velocities = as_vectors(read_row(file, *velocity, matching_row(*velocity, *position, row)));
    }

    const std::string box_name = group + "/box";
    if (!h5::is_group(file, box_name)) throw h5::Error(box_name + " is missing: the file does not say its box");
    const h5::Handle box = h5::open_group(file, box_name);
    if (h5::has_attribute(box, "dimension")) {
        const std::vector<double> dimension = h5::read_doubles_attribute(box, "dimension");
        if (dimension != std::vector<double>{3.0})
            throw h5::Error(box_name + " has dimension " +
                            (dimension.empty() ? std::string("(none)") : std::to_string(dimension.front())) +
                            ": edsim needs 3");
    }
    if (h5::has_attribute(box, "boundary")) {
        const std::vector<std::string> boundary = h5::read_strings_attribute(box, "boundary");
        std::string listed;
        bool periodic = boundary.size() == 3;
        for (const std::string& b : boundary) {
            listed += (listed.empty() ? "" : ", ") + b;
            periodic = periodic && b == "periodic";
        }
        if (!periodic) throw h5::Error(box_name + " has boundary (" + listed + "): edsim needs a periodic box");
    }
    const std::optional<Element> edges = find_element(file, box_name + "/edges");
    if (!edges) throw h5::Error(box_name + "/edges is missing: the file does not say its box");
    const std::vector<double> values = read_row(file, *edges, matching_row(*edges, *position, row));
    if (edges->shape == std::vector<hsize_t>{3}) {
        stored.edges = {values[0], 0, 0, 0, values[1], 0, 0, 0, values[2]};
    } else if (edges->shape == std::vector<hsize_t>{3, 3}) {
        std::copy(values.begin(), values.end(), stored.edges.begin());
    } else {
        throw h5::Error(edges->value + " is " + shape_text(edges->shape) + " a frame, not [3] or [3][3]");
    }
    return stored;
}

}  // namespace

StoredFrame read_h5md_frame(const std::string& path, std::int64_t frame) {
    h5::Handle file;
    try {
        file = h5::open_file(path);
    } catch (const h5::Error&) {
        throw ConfigError(path + ": an HDF5 file that HDF5 cannot open (truncated or damaged)");
    }
    try {
        return read_frame(file, frame);
    } catch (const h5::Error& e) {
        throw ConfigError(path + ": " + e.what());
    }
}

}  // namespace edmd
