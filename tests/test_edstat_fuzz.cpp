// A fuzzer of damaged inputs for `edstat`: one small real run file (made here by edsim in well under
// a second) is truncated at ten offsets, has groups and datasets deleted (HDF5 C API, H5Ldelete)
// or emptied, and is replaced by a foreign HDF5 file, an empty file and a text file; its vacf table is cut and
// garbled for `edstat fit`. Every variant a subcommand needs must end in exit 2 within 5 s, with a
// message naming the file, and leave no output, .partial or .lock behind. Label `robustness`.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "damage_hdf5.hpp"

// GCC 12 warns wrongly about std::string concatenation here (GCC bug 105651, fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wrestrict"

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status = -1;
    std::string err;
    double seconds = 0.0;
};

// Runs a shell command (bounded by `timeout`), with its stderr captured and its wall time measured.
Outcome run_timed(const std::string& command, const fs::path& err_file) {
    const auto start = std::chrono::steady_clock::now();
    const int raw = std::system((command + " 2> '" + err_file.string() + "'").c_str());
    Outcome o;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(err_file);
    std::stringstream s;
    s << in.rdbuf();
    o.err = s.str();
    return o;
}

std::string edstat_binary() {
    const char* other = std::getenv("EDSTAT_UNDER_TEST");  // another edstat to hold to this contract
    return other && *other ? other : EDSTAT_BINARY;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string bytes_of(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// A damaged copy of the run file and the subcommands that read what was damaged.
struct Variant {
    fs::path path;
    std::set<std::string> needed_by;
};

const std::set<std::string> every_command = {"vacf", "msd", "summary", "q6"};
const std::set<std::string> run_readers = {"vacf", "msd", "summary"};  // all of the run but its snapshots' history

// What each deleted link breaks: q6 reads only the config and the snapshots; vacf, msd and summary
// read the whole run (the msd whenever it is there, for D), and each its own correlator.
const std::vector<std::pair<std::string, std::set<std::string>>> deleted_links = {
    {"/h5md", every_command},
    {"/parameters/config", every_command},
    {"/parameters/config_sha256", run_readers},
    {"/parameters/counters", run_readers},
    {"/parameters/counters/wall_time", run_readers},
    {"/results/production", run_readers},
    {"/results/production/temperature", run_readers},
    {"/results/vacf", {"vacf"}},
    {"/results/vacf/sum", {"vacf"}},
    {"/results/msd", {"msd"}},
    {"/results/msd/origins", run_readers},
    {"/particles", every_command},
    {"/particles/all/position/value", every_command},
    {"/particles/all/velocity/value", run_readers},
    {"/particles/all/box/edges/value", every_command},
    {"/parameters/counters/equilibration_collisions", run_readers},  // where production began, for the watch
    {"/results/solid_fraction/step", run_readers},
};

// Datasets replaced by empty ones of the same rank (a run cut short before its first snapshot,
// a scalar never written): shapes of the 32-sphere run made below.
struct Emptied {
    std::string name;
    std::vector<hsize_t> dims;
    std::set<std::string> needed_by;
};
const std::vector<Emptied> emptied_datasets = {
    {"/particles/all/position/value", {0, 32, 3}, every_command},
    {"/particles/all/velocity/value", {0, 32, 3}, run_readers},
    {"/particles/all/box/edges/value", {0, 3, 3}, every_command},
    {"/results/production/temperature", {0}, run_readers},
    {"/results/production/collision_frequency", {0}, run_readers},
    {"/parameters/counters/max_overlap", {0}, run_readers},
    {"/results/vacf/lag", {0}, {"vacf"}},
    {"/results/msd/lag", {0}, run_readers},
    {"/results/solid_fraction/time", {0}, run_readers},
};

// Replaces the dataset `name` of the file at `path` by an empty one of shape `dims`, of doubles.
void replace_with_empty(const fs::path& path, const std::string& name, const std::vector<hsize_t>& dims) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0) << path;
    test::replace_with_empty(file, name, dims);
    H5Fclose(file);
}

class EdstatFuzz : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        char pattern[] = "/tmp/edstat_fuzz_XXXXXX";
        ASSERT_NE(mkdtemp(pattern), nullptr);
        dir_ = pattern;
        std::ofstream(dir_ / "tiny.toml") << "[system]\nparticles = 32\npacking_fraction = 0.3\n[run]\n"
                                             "equilibration = 20\nproduction = 200\nblocks = 4\nseed = 3\n"
                                             "[sample]\ninterval = 0.05\nsnapshot_interval = 2.0\n";
        source_ = dir_ / "source.h5";
        const std::string make = std::string(EDSIM_BINARY) + " run " + quoted(dir_ / "tiny.toml") + " -o " +
                                 quoted(source_) + " > /dev/null 2>&1";
        ASSERT_EQ(std::system(make.c_str()), 0) << make;
        table_ = dir_ / "source_vacf.tsv";
        // The table is made by this build's edstat whichever edstat is under test: it is input data.
        const std::string vacf = std::string(EDSTAT_BINARY) + " vacf " + quoted(source_) + " -o " + quoted(table_) + " 2> /dev/null";
        ASSERT_EQ(std::system(vacf.c_str()), 0) << vacf;
        make_variants();
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    static void make_variants() {
        const std::string run = bytes_of(source_);
        // Ten truncations, from inside the superblock to just short of the end.
        const std::size_t size = run.size();
        for (const std::size_t offset : {std::size_t{8}, std::size_t{100}, std::size_t{1000}, size / 8, size / 4,
                                         size / 2, 2 * size / 3, 7 * size / 8, size - 512, size - 1}) {
            const fs::path path = dir_ / ("truncated_at_" + std::to_string(offset) + ".h5");
            write_bytes(path, run.substr(0, offset));
            variants_.push_back({path, every_command});
        }
        for (const auto& [link, needed_by] : deleted_links) {
            std::string name = link.substr(1);
            for (char& c : name) c = c == '/' ? '-' : c;
            const fs::path path = dir_ / ("without_" + name + ".h5");
            fs::copy_file(source_, path);
            const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
            ASSERT_GE(file, 0);
            ASSERT_GE(H5Ldelete(file, link.c_str(), H5P_DEFAULT), 0) << link;
            H5Fclose(file);
            variants_.push_back({path, needed_by});
        }
        for (const auto& [name, dims, needed_by] : emptied_datasets) {
            std::string file_name = name.substr(1);
            for (char& c : file_name) c = c == '/' ? '-' : c;
            const fs::path path = dir_ / ("emptied_" + file_name + ".h5");
            fs::copy_file(source_, path);
            ASSERT_NO_FATAL_FAILURE(replace_with_empty(path, name, dims));
            variants_.push_back({path, needed_by});
        }
        variants_.push_back({foreign_hdf5(dir_ / "foreign.h5"), every_command});
        write_bytes(dir_ / "empty.h5", "");
        variants_.push_back({dir_ / "empty.h5", every_command});
        write_bytes(dir_ / "text.h5", "[system]\nparticles = 32\nthis is a text file, not HDF5\n");
        variants_.push_back({dir_ / "text.h5", every_command});
    }

    // A valid HDF5 file with content of its own: a group and a 2D dataset of doubles.
    static fs::path foreign_hdf5(const fs::path& path) {
        const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        const hid_t group = H5Gcreate2(file, "/measurements", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const hsize_t dims[2] = {4, 3};
        const double values[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
        const hid_t space = H5Screate_simple(2, dims, nullptr);
        const hid_t set = H5Dcreate2(group, "value", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
        H5Dclose(set);
        H5Sclose(space);
        H5Gclose(group);
        H5Fclose(file);
        return path;
    }

    // Asserts the contract for one bad input: exit 2 in under 5 s, the file named, nothing left.
    static void expect_refused(const std::string& arguments, const fs::path& input, const std::vector<fs::path>& outputs) {
        const Outcome o = run_timed("timeout 10 " + edstat_binary() + " " + arguments, dir_ / "stderr.txt");
        EXPECT_EQ(o.status, 2) << arguments << "\n" << o.err;
        EXPECT_NE(o.err.find(input.filename().string()), std::string::npos) << arguments << ": " << o.err;
        EXPECT_LT(o.seconds, 5.0) << arguments;
        for (const fs::path& out : outputs) {
            EXPECT_FALSE(fs::exists(out)) << arguments;
            EXPECT_FALSE(fs::exists(out.string() + ".partial")) << arguments;
            EXPECT_FALSE(fs::exists(out.string() + ".lock")) << arguments;
            fs::remove(out);
        }
    }

    // A damage the subcommand does not read must not stop it.
    static void expect_accepted(const std::string& arguments, const std::vector<fs::path>& outputs) {
        const Outcome o = run_timed("timeout 10 " + edstat_binary() + " " + arguments, dir_ / "stderr.txt");
        EXPECT_EQ(o.status, 0) << arguments << "\n" << o.err;
        for (const fs::path& out : outputs) fs::remove(out);
    }

    static void fuzz_subcommand(const std::string& kind) {
        const fs::path out = dir_ / (kind + ".tsv"), gr = dir_ / (kind + "_gr.tsv");
        const std::string outputs = " -o " + quoted(out) + (kind == "q6" ? " --gr " + quoted(gr) : "");
        const std::vector<fs::path> written = kind == "q6" ? std::vector<fs::path>{out, gr} : std::vector<fs::path>{out};
        for (const Variant& v : variants_) {
            const std::string arguments = kind + " " + quoted(v.path) + outputs;
            if (v.needed_by.count(kind)) expect_refused(arguments, v.path, written);
            else expect_accepted(arguments, written);
        }
    }

    static fs::path dir_, source_, table_;
    static std::vector<Variant> variants_;
};

fs::path EdstatFuzz::dir_, EdstatFuzz::source_, EdstatFuzz::table_;
std::vector<Variant> EdstatFuzz::variants_;

}  // namespace

TEST_F(EdstatFuzz, VacfRefusesEveryDamagedRunFile) { fuzz_subcommand("vacf"); }
TEST_F(EdstatFuzz, MsdRefusesEveryDamagedRunFile) { fuzz_subcommand("msd"); }
TEST_F(EdstatFuzz, SummaryRefusesEveryDamagedRunFile) { fuzz_subcommand("summary"); }
TEST_F(EdstatFuzz, Q6RefusesEveryDamagedRunFile) { fuzz_subcommand("q6"); }

TEST_F(EdstatFuzz, FitRefusesEveryDamagedTable) {
    const std::string table = bytes_of(table_);
    std::vector<fs::path> damaged;
    auto add = [&](const std::string& name, const std::string& bytes) {
        write_bytes(dir_ / name, bytes);
        damaged.push_back(dir_ / name);
    };
    // Ten cuts, each moved off a line end so that the last line is incomplete (a cut at a line end
    // leaves a shorter, whole table).
    const std::size_t data = table.find("\n", table.find("\nt\t") + 1) + 1;  // the first data row
    for (int k = 0; k < 10; ++k) {
        std::size_t offset = k < 3 ? 1 + k * data / 3 : data + (table.size() - data) * static_cast<std::size_t>(k - 2) / 8;
        while (offset < table.size() && table[offset - 1] == '\n') ++offset;
        if (offset >= table.size()) offset = table.size() - 2;
        add("cut_" + std::to_string(k) + ".tsv", table.substr(0, offset));
    }
    // A field of psi that is not a number, a row with a field too many, a header row lost.
    std::string garbled = table;
    const std::size_t row = table.find("\n", data + 200) + 1, first_tab = garbled.find('\t', row);
    const std::size_t second_tab = garbled.find('\t', first_tab + 1), third_tab = garbled.find('\t', second_tab + 1);
    garbled.replace(second_tab + 1, third_tab - second_tab - 1, "1.0.0");
    add("garbled_field.tsv", garbled);
    std::string extra = table;
    extra.insert(table.find('\n', row), "\t7");
    add("extra_field.tsv", extra);
    std::string headless = table;
    headless.erase(table.find("\nt\t") + 1, data - table.find("\nt\t") - 1);
    add("no_header_row.tsv", headless);
    add("empty.tsv", "");
    add("notes_only.tsv", table.substr(0, table.find("\nt\t") + 1));
    add("text.tsv", "this is not a table\nat all\n");
    damaged.push_back(source_);  // a run file is not a table
    for (const fs::path& input : damaged)
        expect_refused("fit " + quoted(input) + " --column psi --model exp --auto -o " + quoted(dir_ / "fit.tsv"), input,
                       {dir_ / "fit.tsv"});
}
