#include "track_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "h5file.hpp"
#include "input_error.hpp"
#include "table.hpp"

namespace analysis {

namespace h5 = common::h5;

namespace {

const char* const required_columns[] = {"frame", "particle", "t", "x", "y", "z"};
const char* const velocity_columns[] = {"vx", "vy", "vz"};

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    for (std::string field; std::getline(in, field, ',');) fields.push_back(trimmed(field));
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
}

std::string row_name(const std::string& path, std::size_t row, std::size_t line = 0) {
    return path + ": row " + std::to_string(row) + (line ? " (line " + std::to_string(line) + ")" : "");
}

template <typename T>
T parse_field(const std::string& text, const std::string& path, std::size_t row, std::size_t line, const std::string& column) {
    T value{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || text.empty())
        throw InputError(row_name(path, row, line) + ": column " + column + " holds '" + text + "', not " +
                         (std::is_integral_v<T> ? "an integer" : "a number"));
    return value;
}

// The columns a table must have, and whether it has the true velocities, from its column names.
void check_columns(const std::vector<std::string>& names, const std::string& path, bool& has_velocity) {
    auto has = [&](const char* name) { return std::find(names.begin(), names.end(), name) != names.end(); };
    for (const char* name : required_columns)
        if (!has(name))
            throw InputError(path + ": no column '" + name + "'; a track table needs frame, particle, t, x, y, z "
                             "(and optionally vx, vy, vz)");
    const int velocities = has("vx") + has("vy") + has("vz");
    if (velocities != 0 && velocities != 3)
        throw InputError(path + ": of the true velocities vx, vy, vz only some are columns: give all three or none");
    has_velocity = velocities == 3;
}

TrackTable read_csv(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the track table");
    TrackTable table;
    table.path = path;
    std::string line;
    std::vector<std::string> names;
    std::size_t line_number = 0;
    while (names.empty() && std::getline(in, line)) {
        ++line_number;
        if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
        if (!trimmed(line).empty() && trimmed(line)[0] != '#') names = split_commas(line);
    }
    if (names.empty()) throw InputError(path + ": no header row (frame,particle,t,x,y,z)");
    check_columns(names, path, table.has_velocity);
    auto index_of = [&](const char* name) {
        return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    };
    std::vector<double>* columns[] = {&table.t, &table.x, &table.y, &table.z, &table.vx, &table.vy, &table.vz};
    const char* column_names[] = {"t", "x", "y", "z", "vx", "vy", "vz"};
    const std::size_t used = table.has_velocity ? 7 : 4;
    for (std::size_t row = 1; std::getline(in, line);) {
        ++line_number;
        if (trimmed(line).empty() || trimmed(line)[0] == '#') continue;
        const std::vector<std::string> fields = split_commas(line);
        if (fields.size() != names.size())
            throw InputError(row_name(path, row, line_number) + ": " + std::to_string(fields.size()) +
                             " fields, the header names " + std::to_string(names.size()));
        table.frame.push_back(parse_field<std::int64_t>(fields[index_of("frame")], path, row, line_number, "frame"));
        table.particle.push_back(parse_field<std::int64_t>(fields[index_of("particle")], path, row, line_number, "particle"));
        for (std::size_t c = 0; c < used; ++c)
            columns[c]->push_back(parse_field<double>(fields[index_of(column_names[c])], path, row, line_number, column_names[c]));
        table.line.push_back(line_number);
        ++row;
    }
    return table;
}

TrackTable read_hdf5(const std::string& path) {
    TrackTable table;
    table.path = path;
    try {
        const h5::Handle file = h5::open_file(path);
        // An edsim run file holds its virtual camera's table in /results/camera; another file at its root.
        const std::string group = h5::exists(file, "/results/camera/frame") ? "/results/camera/" : "/";
        if (group == "/" && h5::exists(file, "/h5md"))
            throw InputError(path + ": an edsim run file without a camera (no /results/camera): run it with [sample] "
                             "camera_frames > 0");
        std::vector<std::string> names;
        for (const char* name : required_columns)
            if (h5::exists(file, group + name)) names.emplace_back(name);
        for (const char* name : velocity_columns)
            if (h5::exists(file, group + name)) names.emplace_back(name);
        check_columns(names, path, table.has_velocity);
        table.frame = h5::read_int64s(file, group + "frame");
        if (h5::exists(file, "/results/channel/length")) table.periodic_length = h5::read_doubles(file, "/results/channel/length").at(0);
        table.particle = h5::read_int64s(file, group + "particle");
        std::vector<double>* columns[] = {&table.t, &table.x, &table.y, &table.z, &table.vx, &table.vy, &table.vz};
        const char* column_names[] = {"t", "x", "y", "z", "vx", "vy", "vz"};
        for (std::size_t c = 0; c < (table.has_velocity ? 7u : 4u); ++c) {
            *columns[c] = h5::read_doubles(file, group + column_names[c]);
            if (columns[c]->size() != table.frame.size())
                throw InputError(path + ": " + group + column_names[c] + " holds " + std::to_string(columns[c]->size()) +
                                 " values, /frame " + std::to_string(table.frame.size()));
        }
        if (table.particle.size() != table.frame.size())
            throw InputError(path + ": " + group + "particle holds " + std::to_string(table.particle.size()) + " values, frame " +
                             std::to_string(table.frame.size()));
    } catch (const h5::Error& e) {
        throw InputError(path + ": " + e.what());
    }
    return table;
}

bool is_hdf5(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char signature[8] = {};
    in.read(signature, sizeof signature);
    return in.gcount() == 8 && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

// The rules every table keeps, whatever its format.
void check_rows(TrackTable& table) {
    const std::string& path = table.path;
    if (table.size() == 0) throw InputError(path + ": no rows");
    std::map<std::int64_t, std::size_t> row_of_particle;  // in the current frame
    const std::int64_t first_frame = table.frame.front();
    std::int64_t last_frame = first_frame;
    double first_time = table.t.front(), last_time = table.t.front();
    auto row_name = [&](const std::string&, std::size_t row) {
        return analysis::row_name(path, row, table.line.empty() ? 0 : table.line[row - 1]);
    };
    for (std::size_t k = 0; k < table.size(); ++k) {
        const std::size_t row = k + 1;
        if (table.frame[k] < last_frame)
            throw InputError(row_name(path, row) + ": frame " + std::to_string(table.frame[k]) + " after frame " +
                             std::to_string(last_frame) + ": the rows must be sorted by frame");
        if (table.frame[k] != last_frame || k == 0) {
            if (table.frame[k] != last_frame && !(table.t[k] > last_time))
                throw InputError(row_name(path, row) + ": frame " + std::to_string(table.frame[k]) + " at t = " +
                                 format_number(table.t[k]) + ", not after the previous frame's t = " + format_number(last_time));
            row_of_particle.clear();
            last_frame = table.frame[k];
            last_time = table.t[k];
        } else if (table.t[k] != last_time) {
            throw InputError(row_name(path, row) + ": t = " + format_number(table.t[k]) + ", but frame " +
                             std::to_string(table.frame[k]) + " began at t = " + format_number(last_time));
        }
        const auto [at, fresh] = row_of_particle.emplace(table.particle[k], row);
        if (!fresh)
            throw InputError(row_name(path, row) + ": particle " + std::to_string(table.particle[k]) + " in frame " +
                             std::to_string(table.frame[k]) + " again (first at row " + std::to_string(at->second) + ")");
        for (const double value : {table.t[k], table.x[k], table.y[k], table.z[k]})
            if (!std::isfinite(value)) throw InputError(row_name(path, row) + ": a time or position that is not finite");
        if (table.has_velocity)
            for (const double value : {table.vx[k], table.vy[k], table.vz[k]})
                if (!std::isfinite(value)) throw InputError(row_name(path, row) + ": a velocity that is not finite");
    }
    // The uniform clock: every frame's t on t0 + (frame − frame0) Δt, within a millionth of Δt.
    if (last_frame == first_frame) return;
    table.frame_interval = (last_time - first_time) / static_cast<double>(last_frame - first_frame);
    for (std::size_t k = 0; k < table.size(); ++k) {
        const double expected = first_time + static_cast<double>(table.frame[k] - first_frame) * table.frame_interval;
        if (std::fabs(table.t[k] - expected) > 1e-6 * table.frame_interval)
            throw InputError(row_name(path, k + 1) + ": frame " + std::to_string(table.frame[k]) + " at t = " +
                             format_number(table.t[k]) + ", off the uniform frame clock (t = " + format_number(expected) +
                             " from the first and last frames): frames must be equally spaced in time");
    }
}

}  // namespace

TrackTable read_track_table(const std::string& path) {
    TrackTable table = is_hdf5(path) ? read_hdf5(path) : read_csv(path);
    check_rows(table);
    return table;
}

}  // namespace analysis
