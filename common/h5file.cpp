#include "h5file.hpp"

namespace common::h5 {

namespace {

// HDF5 prints its own error stack by default; errors become exceptions here instead.
struct QuietErrors {
    QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
} quiet_errors;

hid_t check(hid_t id, const std::string& what) {
    if (id < 0) throw Error("HDF5: cannot " + what);
    return id;
}

void check_status(herr_t status, const std::string& what) {
    if (status < 0) throw Error("HDF5: cannot " + what);
}

Handle untimed(hid_t list_class) {
    Handle plist(check(H5Pcreate(list_class), "create a property list"), H5Pclose);
    check_status(H5Pset_obj_track_times(plist, 0), "turn off object time tracking");
    return plist;
}

Handle make_space(const std::vector<hsize_t>& dims) {
    if (dims.empty()) return Handle(check(H5Screate(H5S_SCALAR), "create a scalar dataspace"), H5Sclose);
    return Handle(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "create a dataspace"),
                  H5Sclose);
}

template <typename T>
void write_typed(hid_t parent, const std::string& name, const T* data, std::size_t count,
                 const std::vector<hsize_t>& dims, hid_t file_type, hid_t memory_type, const std::string& unit) {
    std::size_t expected = 1;
    for (const hsize_t d : dims) expected *= d;
    if (expected != count) throw Error("HDF5: dataset " + name + " has " + std::to_string(count) +
                                       " values for its shape of " + std::to_string(expected));
    const Handle space = make_space(dims);
    const Handle dcpl = untimed(H5P_DATASET_CREATE);
    const Handle set(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                           "create dataset " + name),
                     H5Dclose);
    if (count > 0) check_status(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
    if (!unit.empty()) set_attribute(set, "unit", unit);
}

template <typename T>
std::vector<T> read_typed(hid_t parent, const std::string& name, hid_t memory_type, H5T_class_t expected_class,
                          std::vector<hsize_t>* dims) {
    if (!exists(parent, name)) throw Error("dataset " + name + " is missing");
    const Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    const Handle type(check(H5Dget_type(set), "read the type of " + name), H5Tclose);
    if (H5Tget_class(type) != expected_class) throw Error("dataset " + name + " is not of the expected type");
    const Handle space(check(H5Dget_space(set), "read the shape of " + name), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> shape(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0) H5Sget_simple_extent_dims(space, shape.data(), nullptr);
    std::size_t count = 1;
    for (const hsize_t d : shape) count *= d;
    std::vector<T> out(count);
    if (count > 0)
        check_status(H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "read " + name);
    if (dims) *dims = shape;
    return out;
}

}  // namespace

Handle& Handle::operator=(Handle&& other) noexcept {
    if (this != &other) {
        if (id_ >= 0 && close_) close_(id_);
        id_ = other.id_;
        close_ = other.close_;
        other.id_ = -1;
    }
    return *this;
}

Handle::~Handle() {
    if (id_ >= 0 && close_) close_(id_);
}

Handle create_file(const std::string& path) {
    const Handle fcpl = untimed(H5P_FILE_CREATE);
    const Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"), H5Pclose);
    check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), "pin the HDF5 format version");
    return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl), "create file " + path), H5Fclose);
}

Handle create_memory_file(const std::string& name) {
    const Handle fcpl = untimed(H5P_FILE_CREATE);
    const Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create a file access list"), H5Pclose);
    // The image of an open file in the 1.8 format (superblock 2) still carries the "open for
    // writing" state and fails its checksum when read back; the earliest format (superblock 0)
    // has neither, and every reader of 1.8 and later reads it.
    check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_EARLIEST, H5F_LIBVER_V18), "pin the HDF5 format version");
    check_status(H5Pset_fapl_core(fapl, std::size_t{1} << 20, 0), "keep the file in memory");
    return Handle(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl), "create file " + name + " in memory"),
                  H5Fclose);
}

std::string file_image(hid_t file) {
    check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the file in memory");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) throw Error("HDF5: cannot measure the file image");
    std::string image(static_cast<std::size_t>(size), '\0');
    if (H5Fget_file_image(file, image.data(), image.size()) != size) throw Error("HDF5: cannot copy the file image");
    return image;
}

Handle open_file(const std::string& path) {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + " is not an HDF5 file");
    return Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open file " + path), H5Fclose);
}

Handle create_group(hid_t parent, const std::string& name) {
    const Handle gcpl = untimed(H5P_GROUP_CREATE);
    return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), "create group " + name),
                  H5Gclose);
}

Handle open_group(hid_t parent, const std::string& name) {
    if (!exists(parent, name)) throw Error("group " + name + " is missing");
    return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose);
}

bool exists(hid_t parent, const std::string& path) {
    // Check each link along the path, as H5Lexists requires.
    std::size_t start = path[0] == '/' ? 1 : 0;
    while (true) {
        const std::size_t slash = path.find('/', start);
        const std::string prefix = path.substr(0, slash);
        if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (slash == std::string::npos) return true;
        start = slash + 1;
    }
}

void write(hid_t parent, const std::string& name, const std::vector<double>& data, const std::vector<hsize_t>& dims,
           const std::string& unit) {
    write_typed(parent, name, data.data(), data.size(), dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, unit);
}

void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data,
           const std::vector<hsize_t>& dims, const std::string& unit) {
    write_typed(parent, name, data.data(), data.size(), dims, H5T_STD_I64LE, H5T_NATIVE_INT64, unit);
}

void write(hid_t parent, const std::string& name, const std::vector<std::int32_t>& data,
           const std::vector<hsize_t>& dims, const std::string& unit) {
    write_typed(parent, name, data.data(), data.size(), dims, H5T_STD_I32LE, H5T_NATIVE_INT32, unit);
}

void write_scalar(hid_t parent, const std::string& name, double value, const std::string& unit) {
    write(parent, name, std::vector<double>{value}, {}, unit);
}

void write_scalar(hid_t parent, const std::string& name, std::int64_t value, const std::string& unit) {
    write(parent, name, std::vector<std::int64_t>{value}, {}, unit);
}

void write_string(hid_t parent, const std::string& name, const std::string& text) {
    const Handle type(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
    check_status(H5Tset_size(type, std::max<std::size_t>(text.size(), 1)), "size a string type");
    check_status(H5Tset_strpad(type, H5T_STR_NULLPAD), "pad a string type");
    const Handle space = make_space({});
    const Handle dcpl = untimed(H5P_DATASET_CREATE);
    const Handle set(check(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                           "create dataset " + name),
                     H5Dclose);
    const std::string padded = text.empty() ? std::string(1, '\0') : text;
    check_status(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()), "write " + name);
}

void hard_link(hid_t parent, const std::string& target, const std::string& name) {
    check_status(H5Lcreate_hard(parent, target.c_str(), parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                 "link " + name + " to " + target);
}

void set_attribute(hid_t object, const std::string& name, const std::string& text) {
    const Handle type(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
    check_status(H5Tset_size(type, std::max<std::size_t>(text.size(), 1)), "size a string type");
    check_status(H5Tset_strpad(type, H5T_STR_NULLPAD), "pad a string type");
    const Handle space = make_space({});
    const Handle attr(check(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name),
                      H5Aclose);
    const std::string padded = text.empty() ? std::string(1, '\0') : text;
    check_status(H5Awrite(attr, type, padded.data()), "write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, const std::vector<std::int32_t>& values) {
    const Handle space = make_space({values.size()});
    const Handle attr(check(H5Acreate2(object, name.c_str(), H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name),
                      H5Aclose);
    check_status(H5Awrite(attr, H5T_NATIVE_INT32, values.data()), "write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, double value) {
    const Handle space = make_space({});
    const Handle attr(check(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name),
                      H5Aclose);
    check_status(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, const std::vector<std::string>& texts) {
    std::size_t width = 1;
    for (const auto& t : texts) width = std::max(width, t.size());
    std::string packed(width * texts.size(), '\0');
    for (std::size_t k = 0; k < texts.size(); ++k) packed.replace(k * width, texts[k].size(), texts[k]);
    const Handle type(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
    check_status(H5Tset_size(type, width), "size a string type");
    check_status(H5Tset_strpad(type, H5T_STR_NULLPAD), "pad a string type");
    const Handle space = make_space({texts.size()});
    const Handle attr(check(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute " + name),
                      H5Aclose);
    check_status(H5Awrite(attr, type, packed.data()), "write attribute " + name);
}

std::vector<double> read_doubles(hid_t parent, const std::string& name, std::vector<hsize_t>* dims) {
    return read_typed<double>(parent, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, dims);
}

std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name, std::vector<hsize_t>* dims) {
    return read_typed<std::int64_t>(parent, name, H5T_NATIVE_INT64, H5T_INTEGER, dims);
}

std::string read_string(hid_t parent, const std::string& name) {
    if (!exists(parent, name)) throw Error("dataset " + name + " is missing");
    const Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    const Handle type(check(H5Dget_type(set), "read the type of " + name), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING) throw Error("dataset " + name + " is not text");
    std::string text(H5Tget_size(type), '\0');
    check_status(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), "read " + name);
    while (!text.empty() && text.back() == '\0') text.pop_back();
    return text;
}

std::string read_string_attribute(hid_t object, const std::string& name) {
    const Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    const Handle type(check(H5Aget_type(attr), "read the type of attribute " + name), H5Tclose);
    std::string text(H5Tget_size(type), '\0');
    check_status(H5Aread(attr, type, text.data()), "read attribute " + name);
    while (!text.empty() && text.back() == '\0') text.pop_back();
    return text;
}

namespace {

H5I_type_t object_type(hid_t parent, const std::string& path) {
    if (!exists(parent, path)) return H5I_BADID;
    const hid_t object = H5Oopen(parent, path.c_str(), H5P_DEFAULT);
    if (object < 0) return H5I_BADID;  // a dangling soft or external link
    const H5I_type_t type = H5Iget_type(object);
    H5Oclose(object);
    return type;
}

}  // namespace

bool is_group(hid_t parent, const std::string& path) { return object_type(parent, path) == H5I_GROUP; }

bool is_dataset(hid_t parent, const std::string& path) { return object_type(parent, path) == H5I_DATASET; }

std::vector<std::string> children(hid_t parent, const std::string& path) {
    const Handle group = open_group(parent, path);
    H5G_info_t info{};
    check_status(H5Gget_info(group, &info), "list group " + path);
    std::vector<std::string> names;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
        const ssize_t length =
            H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
        if (length < 0) throw Error("HDF5: cannot list group " + path);
        std::string name(static_cast<std::size_t>(length) + 1, '\0');
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT);
        name.resize(static_cast<std::size_t>(length));
        names.push_back(name);
    }
    return names;
}

std::vector<hsize_t> shape(hid_t parent, const std::string& name) {
    if (!is_dataset(parent, name)) throw Error("dataset " + name + " is missing");
    const Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    const Handle space(check(H5Dget_space(set), "read the shape of " + name), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) throw Error("HDF5: cannot read the shape of " + name);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    return dims;
}

std::vector<double> read_doubles_row(hid_t parent, const std::string& name, hsize_t index) {
    const std::vector<hsize_t> dims = shape(parent, name);
    if (dims.empty() || index >= dims[0])
        throw Error("dataset " + name + " has no row " + std::to_string(index));
    const Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    const Handle type(check(H5Dget_type(set), "read the type of " + name), H5Tclose);
    const H5T_class_t kind = H5Tget_class(type);
    if (kind != H5T_FLOAT && kind != H5T_INTEGER) throw Error("dataset " + name + " is not numeric");
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = index;
    count[0] = 1;
    std::size_t values = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) values *= dims[k];
    std::vector<double> out(values);
    const Handle file_space(check(H5Dget_space(set), "read the shape of " + name), H5Sclose);
    check_status(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                 "select row " + std::to_string(index) + " of " + name);
    const Handle memory_space = make_space({static_cast<hsize_t>(values)});
    if (values > 0)
        check_status(H5Dread(set, H5T_NATIVE_DOUBLE, memory_space, file_space, H5P_DEFAULT, out.data()),
                     "read row " + std::to_string(index) + " of " + name);
    return out;
}

bool has_attribute(hid_t object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

std::vector<double> read_doubles_attribute(hid_t object, const std::string& name) {
    const Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    const Handle type(check(H5Aget_type(attr), "read the type of attribute " + name), H5Tclose);
    const H5T_class_t kind = H5Tget_class(type);
    if (kind != H5T_FLOAT && kind != H5T_INTEGER) throw Error("attribute " + name + " is not numeric");
    const Handle space(check(H5Aget_space(attr), "read the shape of attribute " + name), H5Sclose);
    const hssize_t count = H5Sget_simple_extent_npoints(space);
    if (count < 0) throw Error("HDF5: cannot read the shape of attribute " + name);
    std::vector<double> out(static_cast<std::size_t>(count));
    if (count > 0) check_status(H5Aread(attr, H5T_NATIVE_DOUBLE, out.data()), "read attribute " + name);
    return out;
}

std::vector<std::string> read_strings_attribute(hid_t object, const std::string& name) {
    const Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
    const Handle type(check(H5Aget_type(attr), "read the type of attribute " + name), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING) throw Error("attribute " + name + " is not text");
    const Handle space(check(H5Aget_space(attr), "read the shape of attribute " + name), H5Sclose);
    const hssize_t count = H5Sget_simple_extent_npoints(space);
    if (count < 0) throw Error("HDF5: cannot read the shape of attribute " + name);
    std::vector<std::string> out;
    if (H5Tis_variable_str(type) > 0) {
        const Handle memory(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
        check_status(H5Tset_size(memory, H5T_VARIABLE), "size a string type");
        // HDF5 converts no strings between ASCII and UTF-8 (h5py writes UTF-8): read them as stored.
        check_status(H5Tset_cset(memory, H5Tget_cset(type)), "set the character set of a string type");
        std::vector<char*> texts(static_cast<std::size_t>(count), nullptr);
        check_status(H5Aread(attr, memory, texts.data()), "read attribute " + name);
        for (const char* t : texts) out.emplace_back(t ? t : "");
        H5Dvlen_reclaim(memory, space, H5P_DEFAULT, texts.data());
        return out;
    }
    const std::size_t width = H5Tget_size(type);
    std::string packed(width * static_cast<std::size_t>(count), '\0');
    if (!packed.empty()) check_status(H5Aread(attr, type, packed.data()), "read attribute " + name);
    for (hssize_t k = 0; k < count; ++k) {
        std::string text = packed.substr(static_cast<std::size_t>(k) * width, width);
        while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
        out.push_back(text);
    }
    return out;
}

haddr_t dataset_offset(hid_t parent, const std::string& name) {
    const Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
    return H5Dget_offset(set);
}

}  // namespace common::h5
