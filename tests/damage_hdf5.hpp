// Damage done to run files on purpose, with the HDF5 C API, for the tests of what edstat refuses.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>
#include <vector>

namespace test {

// Replaces the dataset `name` of an open file by an empty one of shape `dims` (a zero in them),
// of doubles. Call in ASSERT_NO_FATAL_FAILURE.
inline void replace_with_empty(hid_t file, const std::string& name, const std::vector<hsize_t>& dims) {
    ASSERT_GE(H5Ldelete(file, name.c_str(), H5P_DEFAULT), 0) << name;
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(set, 0) << name;
    H5Dclose(set);
    H5Sclose(space);
}

}  // namespace test
