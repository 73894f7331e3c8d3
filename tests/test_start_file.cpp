// start = "file" (engine/start_file.hpp): a run continues from its own run file's last frame bit for
// bit; it starts from XYZ and generic H5MD files written by other programs (write_start_files.py,
// with numpy and h5py), taking N, φ and T0 from them; and it refuses every kind of bad start file
// with exit status 2 and a message naming the file and the problem, before any work.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include "config_file.hpp"
#include "h5file.hpp"
#include "initial_state.hpp"
#include "sha256.hpp"

namespace fs = std::filesystem;
namespace h5 = common::h5;

namespace {

struct Outcome {
    int status;
    std::string error;
};

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// Frame `frame` of an [F][N][3] dataset as vectors.
std::vector<edmd::Vec3> frame_of(const std::string& file_path, const std::string& dataset, hsize_t frame) {
    const h5::Handle file = h5::open_file(file_path);
    const std::vector<double> values = h5::read_doubles_row(file, dataset, frame);
    std::vector<edmd::Vec3> out(values.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
    return out;
}

hsize_t frames_of(const std::string& file_path, const std::string& dataset) {
    const h5::Handle file = h5::open_file(file_path);
    return h5::shape(file, dataset).at(0);
}

void expect_same_vectors(const std::vector<edmd::Vec3>& a, const std::vector<edmd::Vec3>& b, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int axis = 0; axis < 3; ++axis)
            ASSERT_EQ(a[i][axis], b[i][axis]) << what << ": sphere " << i << ", axis " << axis;  // bit for bit
}

// An XYZ frame: N, the comment, one line a sphere.
std::string xyz(const std::vector<std::string>& lines, const std::string& comment, int count = -1) {
    std::string out = std::to_string(count < 0 ? static_cast<int>(lines.size()) : count) + "\n" + comment + "\n";
    for (const std::string& line : lines) out += line + "\n";
    return out;
}

// 64 spheres on a simple cubic grid of spacing 1.5 in a box of edge 6 (φ = 0.155).
std::vector<std::string> grid_lines() {
    std::vector<std::string> lines;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) {
                std::ostringstream line;
                line << "Ar " << 0.75 + 1.5 * i << " " << 0.75 + 1.5 * j << " " << 0.75 + 1.5 * k;
                lines.push_back(line.str());
            }
    return lines;
}

const std::string cubic_box = "Lattice=\"6 0 0 0 6 0 0 0 6\"";

// A small H5MD file of one frame, written with the project's HDF5 layer, with parts left out.
struct H5mdParts {
    bool position = true, box = true;
    int velocity_spheres = -1;  // -1: no velocities
};

void write_h5md(const std::string& path, const H5mdParts& parts) {
    const h5::Handle file = h5::create_file(path);
    const h5::Handle h5md = h5::create_group(file, "h5md");
    h5::set_attribute(h5md, "version", std::vector<std::int32_t>{1, 0});
    const h5::Handle particles = h5::create_group(file, "particles");
    const h5::Handle all = h5::create_group(particles, "all");
    std::vector<double> r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) r.insert(r.end(), {0.75 + 1.5 * i, 0.75 + 1.5 * j, 0.75 + 1.5 * k});
    if (parts.position) {
        const h5::Handle position = h5::create_group(all, "position");
        h5::write(position, "value", r, {1, 64, 3});
        h5::write(position, "step", std::vector<std::int64_t>{0}, {1});
    }
    if (parts.velocity_spheres >= 0) {
        const h5::Handle velocity = h5::create_group(all, "velocity");
        const auto n = static_cast<hsize_t>(parts.velocity_spheres);
        h5::write(velocity, "value", std::vector<double>(3 * n, 0.5), {1, n, 3});
    }
    if (parts.box) {
        const h5::Handle box = h5::create_group(all, "box");
        h5::write(box, "edges", std::vector<double>{6, 6, 6}, {3});
    }
}

class StartFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("edsim_start_file_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name, std::ios::binary) << text;
        return path(name);
    }

    // A config starting from `start_file`, with more lines after [system]'s.
    std::string file_config(const std::string& name, const std::string& start_file, const std::string& system = "",
                            const std::string& more = short_run) {
        return write(name, "[system]\nstart = \"file\"\nstart_file = \"" + start_file + "\"\n" + system + more);
    }

    // Writes a start file with write_start_files.py (numpy, h5py) as another program would.
    std::string python(const std::string& kind, const std::string& name) {
        const std::string out = path(name);
        const std::string command = std::string("/usr/bin/python3 ") + START_FILES_SCRIPT + " " + kind + " " + out;
        EXPECT_EQ(std::system(command.c_str()), 0) << command;
        return out;
    }

    Outcome edsim(const std::string& arguments) {
        const std::string err = path("stderr.txt");
        const std::string command = std::string(EDSIM_BINARY) + " " + arguments + " 2> " + err;
        const int raw = std::system(command.c_str());
        return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(err)};
    }

    static inline const std::string short_run =
        "[run]\nequilibration = 10\nproduction = 40\nblocks = 2\n[sample]\nsnapshot_interval = 2\n";

    fs::path dir_;
};

}  // namespace

// The first case: a run from its own run file's last frame starts exactly where that run
// ended (positions and velocities bit for bit, so the energy is continuous), in the same box, with
// N, φ and T0 stated in agreement; and the new run file says what it started from.
TEST_F(StartFile, ARunContinuesFromItsOwnRunFilesLastFrameBitForBit) {
    const std::string first =
        write("first.toml",
              "[system]\nparticles = 108\npacking_fraction = 0.45\n"
              "[run]\nequilibration = 20\nproduction = 60\nblocks = 2\n[sample]\nsnapshot_interval = 1\n");
    ASSERT_EQ(edsim("run " + first + " -o " + path("first.h5") + " --quiet").status, 0);
    const std::string then =
        file_config("then.toml", "first.h5", "particles = 108\npacking_fraction = 0.45\ntemperature = 1\n");

    const edmd::RunConfig config = edmd::load_config(then);
    EXPECT_EQ(config.particles, 108);
    EXPECT_EQ(config.packing_fraction, 0.45) << "the stated φ gives the file's box exactly, and is kept";
    const std::string positions = "/particles/all/position/value", velocities = "/particles/all/velocity/value";
    const hsize_t frames = frames_of(path("first.h5"), positions);
    ASSERT_GE(frames, 3u);
    {
        const h5::Handle file = h5::open_file(path("first.h5"));
        EXPECT_EQ(config.box_length(), h5::read_doubles_row(file, "/particles/all/box/edges/value", frames - 1).at(0));
    }
    const edmd::InitialState start = edmd::make_initial_state(config);
    expect_same_vectors(start.positions, frame_of(path("first.h5"), positions, frames - 1), "positions");
    expect_same_vectors(start.velocities, frame_of(path("first.h5"), velocities, frames - 1), "velocities");

    // start_frame = 0 and -frames both take the first frame.
    for (const std::string& frame : {std::string("0"), std::to_string(-static_cast<int>(frames))}) {
        const edmd::RunConfig c =
            edmd::load_config(file_config("early.toml", "first.h5", "start_frame = " + frame + "\n"));
        expect_same_vectors(edmd::make_initial_state(c).positions, frame_of(path("first.h5"), positions, 0),
                            "frame " + frame);
    }

    const Outcome o = edsim("run " + then + " -o " + path("then.h5") + " --quiet");
    ASSERT_EQ(o.status, 0) << o.error;
    const h5::Handle before = h5::open_file(path("first.h5")), after = h5::open_file(path("then.h5"));
    const std::vector<double> energy_before = h5::read_doubles(before, "/results/conservation/kinetic_energy");
    const std::vector<double> energy_after = h5::read_doubles(after, "/results/conservation/kinetic_energy");
    EXPECT_EQ(energy_after.at(0), energy_before.at(2)) << "the energy at the start is the energy at the old end";
    EXPECT_EQ(h5::read_int64s(after, "/parameters/counters/overlaps").at(0), 0);
    const std::string text = h5::read_string(after, "/parameters/config");
    EXPECT_NE(text.find("start = \"file\"\nstart_file = \"first.h5\"\nstart_frame = -1\nstart_file_sha256 = \"" +
                        common::sha256_file_hex(path("first.h5")) + "\"\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("particles = 108\npacking_fraction = 0.45\n"), std::string::npos) << text;
    // The canonical text reads back as the same config (it states N, φ, T0 and the hash, all agreeing).
    EXPECT_EQ(edmd::config_text(edmd::parse_config(text, "canonical", dir_.string())), text);
}

// A checkpoint belongs to the start file it began from: change the file and the config's hash
// changes with it, so --resume refuses; put the file back and the run resumes.
TEST_F(StartFile, ACheckpointIsNotResumedWhenTheStartFileChanged) {
    const std::string start = python("lattice", "lattice.xyz");
    const std::string original = read_text(start);
    const std::string config = file_config("long.toml", "lattice.xyz", "",
                                           "[run]\nequilibration = 100\nproduction = 6000\ncheckpoint_interval = 100\n"
                                           "[sample]\ninterval = 0.05\nsnapshot_interval = 5\n");
    const std::string hash_before = common::sha256_hex(edmd::config_text(edmd::load_config(config)));
    const fs::path out = dir_ / "run.h5", checkpoint = dir_ / "run.h5.checkpoint";
    std::vector<std::string> all = {EDSIM_BINARY, "run", config, "-o", out.string(), "--quiet"};
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, EDSIM_BINARY, nullptr, nullptr, argv.data(), environ), 0);
    bool saved = false;
    for (int poll = 0; poll < 20000 && !saved; ++poll) {
        saved = fs::exists(checkpoint);
        if (!saved) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    ASSERT_TRUE(saved) << "the run wrote no checkpoint";
    ASSERT_TRUE(fs::exists(checkpoint)) << "the run ended before it was killed";

    write("lattice.xyz", original.substr(0, original.find('\n') + 1) + "box=7.5 " +
                             original.substr(original.find('\n') + 1));  // the same spheres, another comment
    EXPECT_NE(common::sha256_hex(edmd::config_text(edmd::load_config(config))), hash_before);
    const Outcome refused = edsim("run " + config + " -o " + out.string() + " --resume --quiet");
    EXPECT_EQ(refused.status, 2) << refused.error;
    EXPECT_NE(refused.error.find("another config"), std::string::npos) << refused.error;
    write("lattice.xyz", original);
    const Outcome resumed = edsim("run " + config + " -o " + out.string() + " --resume --quiet");
    EXPECT_EQ(resumed.status, 0) << resumed.error;
}

// An XYZ file written by a script (a simple cubic lattice, a name column, extended XYZ's Lattice=):
// N and φ are the file's, velocities come from the seed as for the FCC start; another with
// velocities and box=L keeps them, plus the mean flow under shear. A relative start_file is found
// from the config's folder, whatever the current directory.
TEST_F(StartFile, StartsFromAnXyzFileWrittenByAScript) {
    python("lattice", "lattice.xyz");
    fs::create_directories(dir_ / "configs");
    const std::string config = file_config("configs/lattice.toml", "../lattice.xyz");
    const Outcome checked = edsim("check " + config);
    ASSERT_EQ(checked.status, 0) << checked.error;
    const edmd::RunConfig c = edmd::load_config(config);
    EXPECT_EQ(c.particles, 125);
    EXPECT_NEAR(c.packing_fraction, 125 * std::numbers::pi / (6 * 7.5 * 7.5 * 7.5), 1e-15);
    EXPECT_EQ(c.box_length(), 7.5);
    const edmd::InitialState s = edmd::make_initial_state(c);
    std::vector<edmd::Vec3> sites;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) sites.push_back({1.5 * (i + 0.5), 1.5 * (j + 0.5), 1.5 * (k + 0.5)});
    expect_same_vectors(s.positions, sites, "lattice sites");
    expect_same_vectors(s.velocities, edmd::initial_velocities(sites, 7.5, 0.0, 1.0, 1), "velocities from the seed");
    const Outcome run = edsim("run " + config + " -o " + path("lattice.h5") + " --quiet");
    ASSERT_EQ(run.status, 0) << run.error;
    const h5::Handle file = h5::open_file(path("lattice.h5"));
    EXPECT_NE(h5::read_string(file, "/parameters/config").find("particles = 125\n"), std::string::npos);
    EXPECT_EQ(h5::read_int64s(file, "/parameters/counters/overlaps").at(0), 0);

    // x y z vx vy vz and box=12.0: the velocities are the file's (T0 too), plus γ̇ (y − L/2) e_x.
    python("random", "random.xyz");
    std::istringstream lines(read_text(path("random.xyz")));
    std::string line;
    std::getline(lines, line);
    std::getline(lines, line);
    std::vector<edmd::Vec3> r, v;
    while (std::getline(lines, line)) {
        std::istringstream fields(line);
        edmd::Vec3 p, u;
        fields >> p.x >> p.y >> p.z >> u.x >> u.y >> u.z;
        r.push_back(p);
        v.push_back(u);
    }
    ASSERT_EQ(r.size(), 200u);
    const edmd::RunConfig at_rest = edmd::load_config(file_config("random.toml", "random.xyz"));
    const edmd::InitialState kept = edmd::make_initial_state(at_rest);
    expect_same_vectors(kept.positions, r, "positions");
    expect_same_vectors(kept.velocities, v, "velocities, not rescaled");
    double sum2 = 0.0;
    for (const auto& u : v) sum2 += edmd::dot(u, u);
    EXPECT_NEAR(at_rest.temperature, sum2 / (3 * 199), 1e-12);  // the script removed the mean velocity
    const edmd::RunConfig sheared = edmd::load_config(
        file_config("sheared.toml", "random.xyz", "", "[dynamics]\nshear_rate = 0.5\nrestitution = 0.9\n" + short_run));
    const edmd::InitialState flowing = edmd::make_initial_state(sheared);
    for (std::size_t i = 0; i < v.size(); ++i) {
        ASSERT_EQ(flowing.velocities[i].x, v[i].x + 0.5 * (r[i].y - 6.0)) << i;
        ASSERT_EQ(flowing.velocities[i].y, v[i].y) << i;
    }
    const Outcome sheared_run = edsim("run " + path("sheared.toml") + " -o " + path("sheared.h5") + " --quiet");
    EXPECT_EQ(sheared_run.status, 0) << sheared_run.error;
}

// A generic H5MD file from h5py: group "atoms", two frames with their steps, fixed box edges (and,
// in the second file, time-dependent edges and single-precision positions), variable-length
// strings in the box's boundary attribute.
TEST_F(StartFile, StartsFromAGenericH5mdFile) {
    for (const std::string kind : {"h5md", "h5md-timed"}) {
        SCOPED_TRACE(kind);
        const std::string file = python(kind, kind + ".h5");
        for (const int frame : {0, -1}) {
            const edmd::RunConfig c =
                edmd::load_config(file_config("c.toml", kind + ".h5", "start_frame = " + std::to_string(frame) + "\n"));
            EXPECT_EQ(c.particles, 150);
            EXPECT_EQ(c.box_length(), 11.0);
            const edmd::InitialState s = edmd::make_initial_state(c);
            const hsize_t row = frame == 0 ? 0 : 1;
            expect_same_vectors(s.positions, frame_of(file, "particles/atoms/position/value", row), "positions");
            expect_same_vectors(s.velocities, frame_of(file, "particles/atoms/velocity/value", row), "velocities");
        }
        const Outcome run = edsim("run " + path("c.toml") + " -o " + path(kind + "-run.h5") + " --quiet");
        EXPECT_EQ(run.status, 0) << run.error;
    }
}

// Every refusal the issue lists, through `edsim check` (and one `edsim run`, which writes nothing):
// exit status 2, the start file named, the problem said.
TEST_F(StartFile, BadStartFilesAreRefusedNamingTheFileAndTheProblem) {
    const std::vector<std::string> grid = grid_lines();
    auto changed = [&](int sphere, const std::string& line) {
        std::vector<std::string> out = grid;
        out[static_cast<std::size_t>(sphere)] = line;
        return out;
    };
    std::ofstream(path("binary.png"), std::ios::binary)
        << std::string("\x89PNG\r\n\x1a\n", 8) << std::string(5000, '\0');
    write_h5md(path("no-box.h5"), {.box = false});
    write_h5md(path("no-position.h5"), {.position = false});
    write_h5md(path("velocity-n.h5"), {.velocity_spheres = 60});
    {
        const h5::Handle foreign = h5::create_file(path("foreign.h5"));
        h5::write(foreign, "data", std::vector<double>{1, 2, 3}, {3});
    }
    const std::string sheared = write("sheared.toml",
                                      "[system]\nparticles = 108\npacking_fraction = 0.3\n[dynamics]\nshear_rate = 1\n"
                                      "restitution = 0.9\n" +
                                          short_run);
    ASSERT_EQ(edsim("run " + sheared + " -o " + path("sheared.h5") + " --quiet").status, 0);
    const std::string run_file = read_text(path("sheared.h5"));
    write("truncated.h5", run_file.substr(0, run_file.size() / 2));
    fs::create_directories(dir_ / "folder.xyz");
    const std::string good = write("good.xyz", xyz(grid, cubic_box));
    const std::string good_sha = common::sha256_file_hex(good);

    struct Case {
        std::string file, contents, system, problem;
    };
    const std::vector<Case> cases = {
        {"overlap.xyz", xyz(changed(1, "Ar 0.75 0.75 1.05"), cubic_box), "",
         "spheres 0 and 1 (counted from 0) overlap by"},
        {"outside.xyz", xyz(changed(5, "Ar 0.75 6.5 0.75"), cubic_box), "", "outside the box"},
        {"negative.xyz", xyz(changed(5, "Ar 0.75 -0.01 0.75"), cubic_box), "", "outside the box"},
        {"not-cubic.xyz", xyz(grid, "Lattice=\"6 0 0 0 6.5 0 0 0 6\""), "", "not cubic"},
        {"tilted.xyz", xyz(grid, "Lattice=\"6 0 0 1 6 0 0 0 6\""), "", "tilted"},
        {"no-box.xyz", xyz(grid, "a comment without a box"), "", "names no box"},
        {"not-periodic.xyz", xyz(grid, cubic_box + " pbc=\"T T F\""), "", "periodic"},
        {"sheared.h5", "", "", "sheared run"},
        {"no-box.h5", "", "", "box is missing"},
        {"no-position.h5", "", "", "position is missing"},
        {"velocity-n.h5", "", "", "where the positions are [64][3]"},
        {"cut-short.xyz", xyz(std::vector<std::string>(grid.begin(), grid.begin() + 60), cubic_box, 64), "",
         "cut short"},
        {"good.xyz", "", "particles = 100\n", "particles = 100 disagrees"},
        {"good.xyz", "", "packing_fraction = 0.2\n", "packing_fraction = 0.2 disagrees"},
        {"good.xyz", "", "start_frame = 1\n", "start_frame = 1 is not among its 1 frames"},
        {"good.xyz", "", "start_frame = -2\n", "start_frame = -2 is not among its 1 frames"},
        {"good.xyz", "", "start_file_sha256 = \"" + std::string(64, '0') + "\"\n", "has changed"},
        {"missing.xyz", "", "", "cannot read the start file"},
        {"folder.xyz", "", "", "is a directory"},
        {"binary.png", "", "", "neither an HDF5 file nor an XYZ file"},
        {"text.txt", "hello\nworld\n", "", "neither an HDF5 file nor an XYZ file"},
        {"foreign.h5", "", "", "without the H5MD group /particles"},
        {"truncated.h5", "", "", "cannot open (truncated or damaged)"},
        {"letters.xyz", xyz(changed(3, "Ar 0.75 abc 0.75"), cubic_box), "", "`abc`, not a finite number"},
        {"nan.xyz", xyz(changed(3, "Ar 0.75 nan 0.75"), cubic_box), "", "`nan`, not a finite number"},
        {"fields.xyz", xyz(changed(3, "Ar 0.75 0.75"), cubic_box), "", "holds 3 fields where"},
        {"few.xyz", xyz(std::vector<std::string>(grid.begin(), grid.begin() + 10), cubic_box), "",
         "runs 32 .. 100000000"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file + " " + c.system);
        if (!c.contents.empty()) write(c.file, c.contents);
        const std::string config = file_config("bad.toml", path(c.file), c.system);
        const Outcome o = edsim("check " + config);
        EXPECT_EQ(o.status, 2) << o.error;
        EXPECT_NE(o.error.find(path(c.file)), std::string::npos) << "the file is not named: " << o.error;
        EXPECT_NE(o.error.find(c.problem), std::string::npos) << o.error;
    }
    // `run` refuses as `check` does, before writing anything; and it may not write over its start.
    const Outcome run = edsim("run " + file_config("bad.toml", path("overlap.xyz")) + " -o " + path("out.h5"));
    EXPECT_EQ(run.status, 2) << run.error;
    EXPECT_FALSE(fs::exists(path("out.h5")));
    const Outcome over = edsim("run " + file_config("over.toml", "good.xyz") + " -o " + good);
    EXPECT_EQ(over.status, 2) << over.error;
    EXPECT_NE(over.error.find("is the input"), std::string::npos) << over.error;
    EXPECT_EQ(common::sha256_file_hex(good), good_sha);
}
