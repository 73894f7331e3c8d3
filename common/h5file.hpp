// A small RAII layer over the HDF5 C API: handles that close themselves, and typed writes and reads
// of whole datasets and attributes. Files are written reproducibly: no object timestamps and
// pinned library-version bounds, so the same data give the same bytes.
// Shared by the engine (writer) and the analysis (reader); it knows nothing of either.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace common::h5 {

struct Error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// An open HDF5 object that closes itself.
class Handle {
public:
    Handle() = default;
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
    Handle& operator=(Handle&& other) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle();
    hid_t id() const { return id_; }
    operator hid_t() const { return id_; }

private:
    hid_t id_ = -1;
    herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path);
// A file built in memory only (HDF5's core driver without a backing store): nothing touches the
// disk until file_image() hands its bytes to a checked writer, so a full disk can never leave a
// half-written HDF5 file, nor HDF5 an unclosable one. `name` appears only in HDF5's messages.
Handle create_memory_file(const std::string& name);
// The complete bytes of an open file (flushed first).
std::string file_image(hid_t file);
Handle open_file(const std::string& path);  // read-only
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& path);

// Whole-dataset writes; dims empty = scalar. `unit` (if given) becomes the dataset's "unit" attribute.
void write(hid_t parent, const std::string& name, const std::vector<double>& data,
           const std::vector<hsize_t>& dims, const std::string& unit = "");
void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data,
           const std::vector<hsize_t>& dims, const std::string& unit = "");
void write(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data,
           const std::vector<hsize_t>& dims, const std::string& unit = "");
void write_scalar(hid_t parent, const std::string& name, double value, const std::string& unit = "");
void write_scalar(hid_t parent, const std::string& name, std::int64_t value, const std::string& unit = "");
void write_string(hid_t parent, const std::string& name, const std::string& text);
void hard_link(hid_t parent, const std::string& target, const std::string& name);

void set_attribute(hid_t object, const std::string& name, const std::string& text);
void set_attribute(hid_t object, const std::string& name, const std::vector<std::int32_t>& values);
void set_attribute(hid_t object, const std::string& name, double value);
void set_attribute(hid_t object, const std::string& name, const std::vector<std::string>& texts);

// Reads; throw Error naming the dataset when it is missing or of the wrong kind.
std::vector<double> read_doubles(hid_t parent, const std::string& name, std::vector<hsize_t>* dims = nullptr);
std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name, std::vector<hsize_t>* dims = nullptr);
std::string read_string(hid_t parent, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);

// For readers of files other programs wrote (H5MD from h5py, MDAnalysis, ...), which may hold
// single precision, variable-length strings and elements that are either groups or datasets.
bool is_group(hid_t parent, const std::string& path);
bool is_dataset(hid_t parent, const std::string& path);
// The names of the links directly under the group `path`, in name order.
std::vector<std::string> children(hid_t parent, const std::string& path);
// The shape of a dataset (empty for a scalar), without reading it.
std::vector<hsize_t> shape(hid_t parent, const std::string& name);
// Row `index` of a dataset along its first dimension (a [F][N][3] dataset gives frame `index` as
// N×3 values), converted to double; reads only that row, however large the dataset.
std::vector<double> read_doubles_row(hid_t parent, const std::string& name, hsize_t index);
bool has_attribute(hid_t object, const std::string& name);
// Every value of a numeric attribute, converted to double.
std::vector<double> read_doubles_attribute(hid_t object, const std::string& name);
// Every string of a text attribute, fixed or variable length (h5py writes the latter).
std::vector<std::string> read_strings_attribute(hid_t object, const std::string& name);

// Byte offset of a contiguous dataset inside its file (for tests that locate a dataset's bytes).
haddr_t dataset_offset(hid_t parent, const std::string& name);

}  // namespace common::h5
