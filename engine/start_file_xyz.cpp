// A start frame from an XYZ file: frames one after another, each the sphere count N on a line of
// its own, a comment line holding the box, and N lines of a sphere each. Columns (engine/README.md):
// `x y z`, `name x y z`, `x y z vx vy vz` or `name x y z vx vy vz`, unless an extended-XYZ
// Properties= field names them. The box: extended XYZ's Lattice="ax ay az bx by bz cx cy cz" or
// box=L. Numbers are read with std::from_chars, so no locale can change them.
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>

#include "start_file.hpp"

namespace edmd {

namespace {

// Thrown inside the reader: the problem, before the file's name is put in front.
struct XyzError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> tokens;
    std::size_t k = 0;
    while (true) {
        k = line.find_first_not_of(" \t\r", k);
        if (k == std::string::npos) return tokens;
        const std::size_t end = line.find_first_of(" \t\r", k);
        tokens.push_back(line.substr(k, end - k));
        if (end == std::string::npos) return tokens;
        k = end;
    }
}

// A number, the whole token (a leading '+' allowed); nothing for text, nan or inf.
std::optional<double> number(const std::string& token) {
    const char* begin = token.data();
    const char* end = begin + token.size();
    if (begin != end && *begin == '+') ++begin;
    double value = 0.0;
    const auto [stop, error] = std::from_chars(begin, end, value);
    if (error != std::errc() || stop != end || !std::isfinite(value)) return std::nullopt;
    return value;
}

std::string quoted(const std::string& text) {
    return "`" + (text.size() > 60 ? text.substr(0, 60) + "..." : text) + "`";
}

// The key=value fields of an (extended) XYZ comment line; values may be "quoted with spaces".
std::map<std::string, std::string> comment_fields(const std::string& line) {
    std::map<std::string, std::string> fields;
    std::size_t k = 0;
    while (k < line.size()) {
        k = line.find_first_not_of(" \t\r", k);
        if (k == std::string::npos) break;
        const std::size_t stop = line.find_first_of("= \t\r", k);
        const std::string key = line.substr(k, stop - k);
        if (stop == std::string::npos || line[stop] != '=') {
            k = stop;
            continue;
        }
        k = stop + 1;
        std::string value;
        if (k < line.size() && line[k] == '"') {
            const std::size_t close = line.find('"', k + 1);
            if (close == std::string::npos)
                throw XyzError("the comment line opens a quote for " + key + " and never closes it");
            value = line.substr(k + 1, close - k - 1);
            k = close + 1;
        } else {
            const std::size_t end = line.find_first_of(" \t\r", k);
            value = line.substr(k, end - k);
            k = end;
        }
        fields[key] = value;
    }
    return fields;
}

std::array<double, 9> box_edges(const std::map<std::string, std::string>& fields) {
    std::array<double, 9> edges{};
    if (const auto lattice = fields.find("Lattice"); lattice != fields.end()) {
        const std::vector<std::string> tokens = split(lattice->second);
        if (tokens.size() != 9) throw XyzError("Lattice=\"" + lattice->second + "\" does not hold 9 numbers");
        for (int k = 0; k < 9; ++k) {
            const auto value = number(tokens[k]);
            if (!value) throw XyzError("Lattice= holds " + quoted(tokens[k]) + ", which is not a finite number");
            edges[k] = *value;
        }
        return edges;
    }
    if (const auto box = fields.find("box"); box != fields.end()) {
        const auto value = number(box->second);
        if (!value) throw XyzError("box=" + box->second + " is not a finite number");
        return {*value, 0, 0, 0, *value, 0, 0, 0, *value};
    }
    throw XyzError("the comment line names no box: it needs Lattice=\"L 0 0 0 L 0 0 0 L\" or box=L");
}

// Where a sphere line keeps its name, position and velocity: column indices, -1 when absent.
struct Columns {
    int count = 0, position = -1, velocity = -1;
};

// Extended XYZ: Properties=name:type:count:..., e.g. species:S:1:pos:R:3:velo:R:3.
Columns named_columns(const std::string& properties) {
    std::vector<std::string> parts;
    std::size_t k = 0;
    while (true) {
        const std::size_t colon = properties.find(':', k);
        parts.push_back(properties.substr(k, colon - k));
        if (colon == std::string::npos) break;
        k = colon + 1;
    }
    if (parts.size() % 3 != 0) throw XyzError("Properties=" + properties + " is not a list of name:type:count");
    Columns c;
    for (std::size_t p = 0; p < parts.size(); p += 3) {
        const std::string& name = parts[p];
        const std::string& type = parts[p + 1];
        const auto count = number(parts[p + 2]);
        if (!count || *count < 1 || *count > 1000 || *count != std::floor(*count) ||
            (type != "S" && type != "R" && type != "I" && type != "L"))
            throw XyzError("Properties=" + properties + " has a column " + name + ":" + type + ":" + parts[p + 2] +
                           " that is not name:S|R|I|L:count");
        const bool vector3 = type == "R" && *count == 3;
        if (name == "pos" && vector3) c.position = c.count;
        if ((name == "velo" || name == "vel" || name == "velocities") && vector3) c.velocity = c.count;
        c.count += static_cast<int>(*count);
    }
    if (c.position < 0) throw XyzError("Properties=" + properties + " has no pos:R:3 column");
    return c;
}

// Without Properties: 3 or 6 numbers, or a name and then 3 or 6 numbers.
Columns plain_columns(std::size_t tokens) {
    switch (tokens) {
        case 3:
            return {3, 0, -1};
        case 4:
            return {4, 1, -1};
        case 6:
            return {6, 0, 3};
        case 7:
            return {7, 1, 4};
        default:
            throw XyzError("a sphere line holds " + std::to_string(tokens) +
                           " fields; edsim reads x y z, name x y z, x y z vx vy vz or name x y z vx vy vz");
    }
}

class Lines {
public:
    explicit Lines(const std::string& path) : in_(path, std::ios::binary) {
        if (!in_) throw XyzError("cannot open it");
    }
    bool next(std::string& line) {
        if (!std::getline(in_, line)) {
            if (in_.bad()) throw XyzError("an I/O error after line " + std::to_string(number_));
            return false;
        }
        ++number_;
        return true;
    }
    std::size_t number() const { return number_; }

private:
    std::ifstream in_;
    std::size_t number_ = 0;
};

// A frame's first line: the sphere count and nothing else.
std::optional<std::int64_t> sphere_count(const std::string& line) {
    const std::vector<std::string> tokens = split(line);
    if (tokens.size() != 1) return std::nullopt;
    std::int64_t n = 0;
    const auto [stop, error] = std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), n);
    if (error != std::errc() || stop != tokens[0].data() + tokens[0].size() || n < 1) return std::nullopt;
    return n;
}

// A text file's first line is short and holds no NUL byte; binary data (or an HDF5 file that
// HDF5 does not recognise) is refused here rather than read as megabytes of one "line".
void check_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const bool has_line = head.find('\n') != std::string::npos || head.size() < 4096;
    if (head.find('\0') != std::string::npos || !has_line || head.empty())
        throw XyzError(
            "neither an HDF5 file nor an XYZ file (an XYZ file is text whose first line is the number of "
            "spheres)");
}

// The start line of every frame, found by reading the counts and skipping the spheres.
std::vector<std::size_t> frame_starts(const std::string& path) {
    Lines lines(path);
    std::vector<std::size_t> starts;
    std::string line;
    while (lines.next(line)) {
        if (split(line).empty()) continue;  // blank lines between or after frames
        const auto n = sphere_count(line);
        if (!n) {
            if (starts.empty())
                throw XyzError("neither an HDF5 file nor an XYZ file: line 1 is " + quoted(line) +
                               ", not the number of spheres");
            throw XyzError("line " + std::to_string(lines.number()) + " is " + quoted(line) +
                           ", not the sphere count of frame " + std::to_string(starts.size()));
        }
        starts.push_back(lines.number());
        for (std::int64_t k = 0; k < *n + 1; ++k)
            if (!lines.next(line))
                throw XyzError("cut short: frame " + std::to_string(starts.size() - 1) + " announces " +
                               std::to_string(*n) + " spheres, and the file ends after " +
                               std::to_string(std::max<std::int64_t>(k - 1, 0)) + " of them (line " +
                               std::to_string(lines.number()) + ")");
    }
    if (starts.empty()) throw XyzError("neither an HDF5 file nor an XYZ file: it holds no frame");
    return starts;
}

StoredFrame read_frame(const std::string& path, std::int64_t frame) {
    check_text(path);
    const std::vector<std::size_t> starts = frame_starts(path);
    const auto frames = static_cast<std::int64_t>(starts.size());
    if (frame < -frames || frame >= frames)
        throw XyzError("[system] start_frame = " + std::to_string(frame) + " is not among its " +
                       std::to_string(frames) + " frames (0 .. " + std::to_string(frames - 1) + ", or -" +
                       std::to_string(frames) + " .. -1 counted from the end)");
    const std::size_t first = starts[static_cast<std::size_t>(frame < 0 ? frames + frame : frame)];

    // The second pass reads the frame; a file that changed in between is cut short or miscounted.
    Lines lines(path);
    std::string line;
    auto next = [&] {
        if (!lines.next(line)) throw XyzError("cut short at line " + std::to_string(lines.number()) + " while read");
    };
    while (lines.number() < first) next();
    const std::optional<std::int64_t> count = sphere_count(line);
    if (!count) throw XyzError("changed while read (line " + std::to_string(first) + ")");
    const std::int64_t n = *count;
    next();
    const auto fields = comment_fields(line);
    StoredFrame stored;
    try {
        stored.edges = box_edges(fields);
    } catch (const XyzError& e) {
        throw XyzError("line " + std::to_string(lines.number()) + ": " + e.what());
    }
    if (const auto pbc = fields.find("pbc");
        pbc != fields.end() && split(pbc->second) != std::vector<std::string>{"T", "T", "T"})
        throw XyzError("line " + std::to_string(lines.number()) + ": pbc=\"" + pbc->second +
                       "\": edsim needs a box periodic along all three edges");
    const auto properties = fields.find("Properties");
    std::optional<Columns> columns;
    if (properties != fields.end()) columns = named_columns(properties->second);
    stored.positions.resize(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
        next();
        const std::vector<std::string> tokens = split(line);
        const std::string at = "line " + std::to_string(lines.number()) + " (sphere " + std::to_string(i) + "): ";
        try {
            if (!columns) columns = plain_columns(tokens.size());
            if (i == 0 && columns->velocity >= 0) stored.velocities.resize(static_cast<std::size_t>(n));
            if (static_cast<int>(tokens.size()) != columns->count)
                throw XyzError("holds " + std::to_string(tokens.size()) +
                               " fields where the frame's sphere lines hold " + std::to_string(columns->count));
            auto vector_at = [&](int column) {
                double v[3];
                for (int k = 0; k < 3; ++k) {
                    const auto value = number(tokens[static_cast<std::size_t>(column + k)]);
                    if (!value)
                        throw XyzError("field " + std::to_string(column + k + 1) + " is " +
                                       quoted(tokens[static_cast<std::size_t>(column + k)]) + ", not a finite number");
                    v[k] = *value;
                }
                return Vec3{v[0], v[1], v[2]};
            };
            stored.positions[static_cast<std::size_t>(i)] = vector_at(columns->position);
            if (columns->velocity >= 0) stored.velocities[static_cast<std::size_t>(i)] = vector_at(columns->velocity);
        } catch (const XyzError& e) {
            throw XyzError(at + e.what());
        }
    }
    return stored;
}

}  // namespace

StoredFrame read_xyz_frame(const std::string& path, std::int64_t frame) {
    try {
        return read_frame(path, frame);
    } catch (const XyzError& e) {
        throw ConfigError(path + ": " + e.what());
    }
}

}  // namespace edmd
