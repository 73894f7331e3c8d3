// The contract of `edsim run` as a user meets it: bad input exits 2 naming the key, writes nothing;
// the same config and seed give the same bytes, another seed gives other results.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <fcntl.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "h5file.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status;
    std::string stderr_text;
};

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("edsim_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string write_config(const std::string& name, const std::string& text) {
        const fs::path path = dir_ / name;
        std::ofstream(path) << text;
        return path.string();
    }

    Outcome run(const std::string& arguments) {
        const fs::path err = dir_ / "stderr.txt";
        const std::string command = std::string(EDSIM_BINARY) + " " + arguments + " 2> " + err.string();
        const int raw = std::system(command.c_str());
        std::ifstream in(err);
        std::stringstream text;
        text << in.rdbuf();
        return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
    }

    // Nothing but the configs and the captured stderr may be left in the directory.
    std::vector<std::string> outputs() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir_)) {
            const std::string name = entry.path().filename().string();
            if (name.ends_with(".toml") || name == "stderr.txt") continue;
            names.push_back(name);
        }
        return names;
    }

    fs::path dir_;
};

const std::string small_run = "[system]\nparticles = 108\npacking_fraction = 0.4\n"
                              "[dynamics]\nrestitution = 0.9\nshear_rate = 1.0\n"
                              "[run]\nequilibration = 10\nproduction = 50\nblocks = 5\n";

// A run long enough to be stopped mid-way, with a checkpoint every 100 collisions per sphere.
const std::string checkpointed_run = "[system]\nparticles = 500\npacking_fraction = 0.5\n"
                                     "[dynamics]\nrestitution = 0.9\nshear_rate = 1.0\n"
                                     "[run]\nequilibration = 100\nproduction = 1500\ncheckpoint_interval = 100\n"
                                     "[sample]\ninterval = 0.01\nthermo_interval = 0.5\nsnapshot_interval = 5\n";

std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Run files of identical runs agree byte for byte once the four wall-clock datasets are blanked
// (and `also`: runs on other --threads differ in the threads and the rings' bytes too).
void expect_same_run_file(const fs::path& a_path, const fs::path& b_path, std::vector<const char*> also = {}) {
    std::string a = read_bytes(a_path), b = read_bytes(b_path);
    ASSERT_EQ(a.size(), b.size());
    const auto file = common::h5::open_file(a_path.string());
    std::vector<const char*> blanked = {"/parameters/counters/wall_time", "/parameters/counters/collisions_per_second",
                                        "/parameters/counters/production_wall_time",
                                        "/parameters/counters/start_wall_time"};
    blanked.insert(blanked.end(), also.begin(), also.end());
    for (const char* name : blanked) {
        const haddr_t at = common::h5::dataset_offset(file, name);
        ASSERT_NE(at, HADDR_UNDEF) << name;
        a.replace(at, 8, 8, '\0');
        b.replace(at, 8, 8, '\0');
    }
    EXPECT_TRUE(a == b) << a_path << " and " << b_path << " differ";
}

// Starts edsim in the background; returns its pid.
pid_t spawn_edsim(const std::vector<std::string>& arguments, const fs::path& err) {
    std::vector<std::string> all = {EDSIM_BINARY};
    all.insert(all.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    posix_spawn(&pid, EDSIM_BINARY, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return pid;
}

// Waits until the checkpoint file has been (re)written `count` times; each write renames a new file
// into place, so a new inode means a new checkpoint.
bool wait_for_checkpoints(const fs::path& checkpoint, int count, pid_t pid) {
    ino_t last = 0;
    int seen = 0;
    for (int poll = 0; poll < 20000; ++poll) {
        struct stat info{};
        if (stat(checkpoint.c_str(), &info) == 0 && info.st_ino != last) {
            last = info.st_ino;
            if (++seen >= count) return true;
        }
        if (waitpid(pid, nullptr, WNOHANG) == pid) return false;  // finished first
        std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return false;
}

}  // namespace

// Sheared (cell lists) and at rest (neighbour lists: centres, lists and the capacities of lists and
// cells are state; a wide shell, 0.9, puts about eight centres in a cell and long lists).
TEST_F(Cli, KilledAndResumedRunWritesTheSameFileAsAnUninterruptedOne) {
    std::string at_rest = checkpointed_run;
    at_rest.replace(at_rest.find("restitution = 0.9\nshear_rate = 1.0"), 34, "restitution = 1.0\nshear_rate = 0.0");
    at_rest.replace(at_rest.find("checkpoint_interval = 100"), 25, "checkpoint_interval = 100\nneighbour_shell = 0.9");
    // The virtual camera's frames so far are state too, and its noise must be drawn alike.
    const std::string filmed = checkpointed_run + "camera_frames = 300\ncamera_interval = 0.05\ncamera_noise = 0.05\n";
    for (const std::string& text : {checkpointed_run, at_rest, filmed}) {
        SCOPED_TRACE(text);
        const std::string config = write_config("long.toml", text);
        ASSERT_EQ(run("run " + config + " -o " + (dir_ / "whole.h5").string()).status, 0);
        EXPECT_FALSE(fs::exists(dir_ / "whole.h5.checkpoint")) << "a finished run leaves no checkpoint";
        const fs::path out = dir_ / "killed.h5";
        const pid_t pid = spawn_edsim({"run", config, "-o", out.string()}, dir_ / "killed.err");
        ASSERT_TRUE(wait_for_checkpoints(dir_ / "killed.h5.checkpoint", 2, pid)) << "the run ended before two checkpoints";
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        EXPECT_FALSE(fs::exists(out)) << "a killed run leaves no run file";
        // Without --resume the checkpoint is protected; with it the run continues.
        EXPECT_EQ(run("run " + config + " -o " + out.string()).status, 2);
        ASSERT_EQ(run("run " + config + " -o " + out.string() + " --resume").status, 0);
        expect_same_run_file(dir_ / "whole.h5", out);
        EXPECT_FALSE(fs::exists(dir_ / "killed.h5.checkpoint"));
        fs::remove(dir_ / "whole.h5");
        fs::remove(out);
    }
}

// --threads 2 sums the correlator on a second thread: the same run file but for the threads and the
// rings' bytes; a run killed on two threads resumes on two, and is refused on one; SIGTERM saves
// and stops it as on one thread.
TEST_F(Cli, TwoThreadsWriteTheSameResultsAndResumeOnlyOnTwo) {
    const std::string config = write_config("long.toml", checkpointed_run);
    ASSERT_EQ(run("run " + config + " -o " + (dir_ / "one.h5").string()).status, 0);
    ASSERT_EQ(run("run " + config + " -o " + (dir_ / "two.h5").string() + " --threads 2").status, 0);
    const std::vector<const char*> differ = {"/parameters/counters/threads",
                                             "/parameters/counters/correlator_bytes_per_sphere"};
    expect_same_run_file(dir_ / "one.h5", dir_ / "two.h5", differ);
    const auto one = common::h5::open_file((dir_ / "one.h5").string());
    const auto two = common::h5::open_file((dir_ / "two.h5").string());
    EXPECT_EQ(common::h5::read_int64s(one, differ[0]).at(0), 1);
    EXPECT_EQ(common::h5::read_int64s(two, differ[0]).at(0), 2);
    EXPECT_GT(common::h5::read_doubles(two, differ[1]).at(0), common::h5::read_doubles(one, differ[1]).at(0))
        << "the background keeps one batch more in its rings";
    const fs::path out = dir_ / "killed.h5";
    const pid_t pid = spawn_edsim({"run", config, "-o", out.string(), "--threads", "2"}, dir_ / "killed.err");
    ASSERT_TRUE(wait_for_checkpoints(dir_ / "killed.h5.checkpoint", 2, pid)) << "the run ended before two checkpoints";
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    const Outcome refused = run("run " + config + " -o " + out.string() + " --resume");
    EXPECT_EQ(refused.status, 2);
    EXPECT_NE(refused.stderr_text.find("--threads"), std::string::npos) << refused.stderr_text;
    ASSERT_EQ(run("run " + config + " -o " + out.string() + " --resume --threads 2").status, 0);
    expect_same_run_file(dir_ / "two.h5", out);
    // SIGTERM reaches the thread that saves (the helper blocks it): a checkpoint, exit 130, resumed.
    const fs::path stopped = dir_ / "stopped.h5";
    const pid_t term = spawn_edsim({"run", config, "-o", stopped.string(), "--threads", "2"}, dir_ / "stopped.err");
    ASSERT_TRUE(wait_for_checkpoints(dir_ / "stopped.h5.checkpoint", 1, term));
    kill(term, SIGTERM);
    int status = 0;
    waitpid(term, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << read_bytes(dir_ / "stopped.err");
    ASSERT_EQ(run("run " + config + " -o " + stopped.string() + " --resume --threads 2").status, 0);
    expect_same_run_file(dir_ / "two.h5", stopped);
    const Outcome bad = run("run " + config + " -o " + (dir_ / "three.h5").string() + " --threads 3");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.stderr_text.find("--threads"), std::string::npos) << bad.stderr_text;
    EXPECT_FALSE(fs::exists(dir_ / "three.h5"));
}

TEST_F(Cli, TerminatedRunSavesItsStateAndResumesToTheSameFile) {
    const std::string config = write_config("long.toml", checkpointed_run);
    ASSERT_EQ(run("run " + config + " -o " + (dir_ / "whole.h5").string()).status, 0);
    const fs::path out = dir_ / "stopped.h5";
    const pid_t pid = spawn_edsim({"run", config, "-o", out.string()}, dir_ / "stopped.err");
    ASSERT_TRUE(wait_for_checkpoints(dir_ / "stopped.h5.checkpoint", 1, pid));
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << "a stopped run must exit non-zero";
    EXPECT_NE(read_bytes(dir_ / "stopped.err").find("--resume"), std::string::npos) << read_bytes(dir_ / "stopped.err");
    ASSERT_EQ(run("run " + config + " -o " + out.string() + " --resume").status, 0);
    expect_same_run_file(dir_ / "whole.h5", out);
}

TEST_F(Cli, CorruptOrTruncatedCheckpointsAreRefused) {
    const std::string config = write_config("long.toml", checkpointed_run);
    const fs::path out = dir_ / "run.h5", checkpoint = dir_ / "run.h5.checkpoint";
    const pid_t pid = spawn_edsim({"run", config, "-o", out.string()}, dir_ / "run.err");
    ASSERT_TRUE(wait_for_checkpoints(checkpoint, 1, pid));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    const std::string good = read_bytes(checkpoint);
    // One flipped byte in the middle of the state.
    std::string flipped = good;
    flipped[flipped.size() / 2] ^= 0x40;
    std::ofstream(checkpoint, std::ios::binary) << flipped;
    Outcome o = run("run " + config + " -o " + out.string() + " --resume");
    EXPECT_EQ(o.status, 2);
    EXPECT_NE(o.stderr_text.find("corrupt"), std::string::npos) << o.stderr_text;
    // Cut short.
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 3);
    o = run("run " + config + " -o " + out.string() + " --resume");
    EXPECT_EQ(o.status, 2);
    EXPECT_NE(o.stderr_text.find("truncated"), std::string::npos) << o.stderr_text;
    // Written by another edsim: the engine version in its header differs by one character.
    ASSERT_EQ(run("--version > " + (dir_ / "version.txt").string()).status, 0);
    std::string engine = read_bytes(dir_ / "version.txt");
    engine = engine.substr(0, engine.find('\n'));
    ASSERT_EQ(engine.rfind("edsim ", 0), 0u) << "--version must print 'edsim VERSION': " << engine;
    engine = engine.substr(6);
    ASSERT_FALSE(engine.empty());
    std::string other_engine = good;
    const std::size_t at = other_engine.find(engine);
    ASSERT_NE(at, std::string::npos) << "the checkpoint does not name the engine " << engine;
    other_engine[at] = other_engine[at] == 'x' ? 'y' : 'x';
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << other_engine;
    o = run("run " + config + " -o " + out.string() + " --resume");
    EXPECT_EQ(o.status, 2);
    EXPECT_NE(o.stderr_text.find("written by edsim"), std::string::npos) << o.stderr_text;
    // Made from another config.
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << good;
    std::string changed = checkpointed_run;
    changed.replace(changed.find("restitution = 0.9"), 17, "restitution = 0.8");
    o = run("run " + write_config("changed.toml", changed) + " -o " + out.string() + " --resume");
    EXPECT_EQ(o.status, 2);
    EXPECT_NE(o.stderr_text.find("another config"), std::string::npos) << o.stderr_text;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, ConfigErrorsExitTwoNameTheKeyAndWriteNothing) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"[dynamics]\nrestitution = 1.5\n", "[dynamics] restitution"},
        {"[system]\npacking_fraction = 0.75\n", "[system] packing_fraction"},
        {"[system]\nparticles = 100\n", "[system] particles"},
        {"[dynamics]\nshear_rate = -0.5\n", "[dynamics] shear_rate"},
        {"[run]\nproduction = -1\n", "[run] production"},
        {"[run]\nequilibration = -1\n", "[run] equilibration"},
        {"[run]\nbogus = 1\n", "unknown key [run] bogus"},
        {"[run\n", "malformed TOML"},
        {"[sample]\ninterval = 0\n", "[sample] interval"},
        {"[run]\nproduction = 1\nblocks = 1000\n", "[run] blocks = 1000 is more than"},
        {"[dynamics]\nshear_rate = 1.0\n[run]\nneighbours = \"lists\"\n", "[run] neighbours = \"lists\" needs shear_rate = 0"},
        {"[system]\nparticles = 32\n[run]\nneighbours = \"lists\"\n", "[run] neighbours = \"lists\" needs a box edge"},
        {"[run]\nneighbours = \"verlet\"\n", "[run] neighbours"},
        {"[run]\nneighbour_shell = 1.5\n", "[run] neighbour_shell"},
    };
    for (const auto& [text, key] : cases) {
        const std::string config = write_config("bad.toml", text);
        const Outcome out = run("run " + config + " -o " + (dir_ / "run.h5").string());
        EXPECT_EQ(out.status, 2) << text;
        EXPECT_NE(out.stderr_text.find(key), std::string::npos) << "stderr: " << out.stderr_text;
        EXPECT_NE(out.stderr_text.find("bad.toml"), std::string::npos) << "the file must be named";
        EXPECT_TRUE(outputs().empty()) << "no output may be left for: " << text;
    }
}

TEST_F(Cli, MissingConfigAndBadOutputPathsExitTwo) {
    EXPECT_EQ(run("run " + (dir_ / "none.toml").string() + " -o " + (dir_ / "run.h5").string()).status, 2);
    const std::string config = write_config("ok.toml", small_run);
    const Outcome no_dir = run("run " + config + " -o " + (dir_ / "missing" / "run.h5").string());
    EXPECT_EQ(no_dir.status, 2);
    EXPECT_NE(no_dir.stderr_text.find("does not exist"), std::string::npos) << no_dir.stderr_text;
    EXPECT_EQ(run("run " + config).status, 2) << "the output option is required";
    // /proc cannot hold files, whoever asks (root passes every permission check).
    const Outcome unwritable = run("run " + config + " -o /proc/edsim-test.h5");
    EXPECT_EQ(unwritable.status, 2);
    EXPECT_NE(unwritable.stderr_text.find("/proc/edsim-test.h5"), std::string::npos) << unwritable.stderr_text;
    EXPECT_TRUE(outputs().empty());
}

TEST_F(Cli, SameSeedGivesTheSameBytesAndAnotherSeedOtherResults) {
    const std::string config = write_config("run.toml", small_run);
    ASSERT_EQ(run("run " + config + " -o " + (dir_ / "a.h5").string()).status, 0);
    ASSERT_EQ(run("run " + config + " -o " + (dir_ / "b.h5").string()).status, 0);
    // The wall clock is the one thing two identical runs may not share.
    expect_same_run_file(dir_ / "a.h5", dir_ / "b.h5");
    // Another seed: other velocities, so another final state.
    std::string other = small_run;
    other.replace(other.find("[run]\n"), 6, "[run]\nseed = 2\n");
    const std::string config2 = write_config("run2.toml", other);
    ASSERT_EQ(run("run " + config2 + " -o " + (dir_ / "c.h5").string()).status, 0);
    const auto fa = common::h5::open_file((dir_ / "a.h5").string());
    const auto fc = common::h5::open_file((dir_ / "c.h5").string());
    EXPECT_NE(common::h5::read_doubles(fa, "/particles/all/velocity/value"),
              common::h5::read_doubles(fc, "/particles/all/velocity/value"));
    EXPECT_EQ(common::h5::read_int64s(fc, "/parameters/seed").at(0), 2);
}

// A long compressed start (10^5 spheres: tens of seconds of growth) reports its progress and stops
// on SIGTERM like the dynamics do, with exit 130; with no checkpoint yet it says so instead of
// proposing --resume, and leaves nothing behind.
TEST_F(Cli, TerminatedDuringTheCompressedStartStopsAndLeavesNothing) {
    const std::string config = write_config("grow.toml",
                                            "[system]\nparticles = 100000\npacking_fraction = 0.5\nstart = \"compressed\"\n"
                                            "[run]\nequilibration = 1\nproduction = 1\nblocks = 1\n"
                                            "[sample]\ncorrelator = \"off\"\n");
    const fs::path out = dir_ / "grow.h5", err = dir_ / "grow.err";
    const pid_t pid = spawn_edsim({"run", config, "-o", out.string()}, err);
    bool growing = false;
    for (int poll = 0; poll < 1200 && !growing; ++poll) {  // up to two minutes on a loaded machine
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        growing = read_bytes(err).find("compressed start, phi = ") != std::string::npos;
    }
    ASSERT_TRUE(growing) << "no progress line from the growth: " << read_bytes(err);
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130) << read_bytes(err);
    EXPECT_NE(read_bytes(err).find("while making the compressed start; nothing was saved yet"), std::string::npos)
        << read_bytes(err);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir_ / "grow.h5.checkpoint"));
    EXPECT_FALSE(fs::exists(dir_ / "grow.h5.partial"));
}
