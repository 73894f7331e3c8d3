// edsim against bad input, full disks, kills and concurrent writers (CTest label `robustness`).
// Each test names the failure it keeps fixed. Every file lives in the test's own temporary folder;
// device nodes are never opened for writing (a FIFO made here stands in for "not a regular file").
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "config.hpp"
#include "h5file.hpp"
#include "progress.hpp"
#include "simulation.hpp"

// GCC 12 warns wrongly about std::string concatenation here (GCC bug 105651, fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wrestrict"

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status = -1;  // exit status, or 128 + signal
    std::string error;  // what it wrote on stderr
    double seconds = 0.0;
};

// Runs edsim with `arguments` (no shell: empty strings and odd bytes pass as they are), stdout and
// stderr to `err`; `file_limit` > 0 sets RLIMIT_FSIZE in the child (ulimit -f).
pid_t spawn(const std::vector<std::string>& arguments, const fs::path& err, rlim_t file_limit = 0) {
    // EDSIM_UNDER_TEST runs the suite against another binary (say, an older edsim, to count
    // what it got wrong); by default the one this build made.
    const char* other = std::getenv("EDSIM_UNDER_TEST");
    std::vector<std::string> words = {other != nullptr && *other != '\0' ? other : EDSIM_BINARY};
    words.insert(words.end(), arguments.begin(), arguments.end());
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (auto& w : words) argv.push_back(w.data());
        argv.push_back(nullptr);
        std::FILE* out = std::freopen(err.c_str(), "w", stderr);
        if (out == nullptr || dup2(fileno(stderr), STDOUT_FILENO) < 0) _exit(126);
        if (file_limit > 0) {
            const rlimit limit{file_limit, file_limit};
            setrlimit(RLIMIT_FSIZE, &limit);
        }
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

// Waits for our child `pid`; one still running after `limit` seconds (an edsim that loops) is
// killed (by its pid: it is ours) and reported as status 128 + SIGKILL.
Outcome wait_for(pid_t pid, const fs::path& err, std::chrono::steady_clock::time_point started,
                 double limit = 60.0) {
    int raw = 0;
    while (waitpid(pid, &raw, WNOHANG) == 0) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > limit) {
            kill(pid, SIGKILL);
            waitpid(pid, &raw, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    Outcome o;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    std::ifstream in(err);
    std::stringstream text;
    text << in.rdbuf();
    o.error = text.str();
    return o;
}

class EdsimRobustness : public ::testing::Test {
protected:
    void SetUp() override {
        char pattern[] = "/tmp/edsim_robust_XXXXXX";
        ASSERT_NE(mkdtemp(pattern), nullptr);
        dir_ = pattern;
    }
    void TearDown() override {
        if (mounted_) umount2(mount_point_.c_str(), MNT_DETACH);
        fs::remove_all(dir_);
    }

    fs::path path(const std::string& name) const { return dir_ / name; }

    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(path(name), std::ios::binary) << text;
        return path(name).string();
    }

    Outcome edsim(const std::vector<std::string>& arguments, rlim_t file_limit = 0, double limit = 60.0) {
        const auto started = std::chrono::steady_clock::now();
        const fs::path err = path("stderr.txt");
        return wait_for(spawn(arguments, err, file_limit), err, started, limit);
    }

    // Names in `folder` other than the ones listed.
    static std::vector<std::string> extra_files(const fs::path& folder, const std::vector<std::string>& allowed) {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(folder)) {
            const std::string name = entry.path().filename().string();
            if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) names.push_back(name);
        }
        return names;
    }

    // A small tmpfs inside the test folder, where the kernel lets us mount one (root with
    // CAP_SYS_ADMIN); empty otherwise.
    fs::path small_disk(const std::string& size) {
        mount_point_ = path("disk");
        fs::create_directories(mount_point_);
        const std::string options = "size=" + size;
        if (mount("edsim-test", mount_point_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) return {};
        mounted_ = true;
        return mount_point_;
    }

    fs::path dir_, mount_point_;
    bool mounted_ = false;
};

const std::string small_run = R"([system]
particles = 500
packing_fraction = 0.5
[run]
equilibration = 5
production = 200
checkpoint_interval = 100
[sample]
correlator = "off"
snapshot_interval = 0.1
)";

// --------------------------------------------------------------- the config fuzzer

// One generated bad config: its text, and what the message must name.
struct Variant {
    std::string text, named;
};

// The documented allowed range of a numeric key, read from `edsim keys`' table ("[a, b]", "(a, b]",
// "a .. b"), so that the fuzzer knows from the documentation, not the parser, what lies outside.
struct Range {
    double lo = 0, hi = 0;
    bool lo_open = false, hi_open = false, integer = false;
};

bool parse_range(const std::string& allowed, Range& range) {
    std::string text = allowed;
    if (text.find("..") != std::string::npos) {
        range.integer = true;
        const auto dots = text.find("..");
        range.lo = std::stod(text.substr(0, dots));
        range.hi = std::stod(text.substr(dots + 2));
        return true;
    }
    if (text.size() < 5 || (text[0] != '[' && text[0] != '(')) return false;
    range.lo_open = text[0] == '(';
    range.hi_open = text.back() == ')';
    const auto comma = text.find(',');
    const std::string lo = text.substr(1, comma - 1), hi = text.substr(comma + 1, text.size() - comma - 2);
    range.lo = lo.find("inf") != std::string::npos ? -INFINITY : std::stod(lo);
    range.hi = hi.find("inf") != std::string::npos ? INFINITY : std::stod(hi);
    return true;
}

std::string real(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream os;
    os.precision(17);
    os << v;
    std::string s = os.str();
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::vector<Variant> bad_configs() {
    std::vector<Variant> out;
    for (const auto& key : edmd::config_keys()) {
        const std::string head = "[" + key.section + "]\n" + key.name + " = ";
        auto add = [&](const std::string& value) { out.push_back({head + value + "\n", key.name}); };
        // Every key refuses a value of another kind.
        add("true");
        add("[1, 2]");
        add("{ a = 1 }");
        add("1979-05-27T07:32:00Z");
        if (key.unit == "-") {  // a text key
            add("\"no such choice\"");
            add("\"\"");
            add("1");
            add("\"fcc\\u0000\"");
            continue;
        }
        add("\"1\"");
        Range range;
        if (!parse_range(key.allowed, range)) {
            ADD_FAILURE() << "cannot read the documented range of " << key.name << ": " << key.allowed;
            continue;
        }
        if (range.integer) {
            add("1.5");
            add(std::to_string(static_cast<long long>(range.lo) - 1));
            add("99999999999999999999999");  // beyond 64 bits
            if (std::isfinite(range.hi)) add(real(range.hi * 10 + 1));
            add("nan");
            continue;
        }
        add("nan");
        add("-nan");
        if (std::isfinite(range.hi)) {
            add("inf");
            add(real(range.hi * 1.5 + 1));
            add("1e308");
        }
        add("-inf");
        add(real(range.lo - 1.0));
        add("-1e308");
        if (range.lo > 0) add(real(range.lo / 2));
        if (range.lo_open) add(real(range.lo));
        if (range.lo == 0 && !range.lo_open) add("-1e-300");
    }
    // The structure of the file.
    out.push_back({"[system]\nparticles = 500\nparticles = 500\n", "particles"});
    out.push_back({"[system]\n[system]\n", "system"});
    out.push_back({"[system\nparticles = 500\n", "line 1"});
    out.push_back({"particles = 500\n", "particles"});
    out.push_back({"[nonsense]\n", "nonsense"});
    out.push_back({"[system]\nparticle = 500\n", "particle"});
    out.push_back({"[system]\nstart = \"\xff\xfe\"\n", "line 2"});
    out.push_back({"[system]\nstart = \xc3\x28\n", "line 2"});
    out.push_back({"\xef\xbb\xbf[system]\nparticles == 500\n", "line 2"});
    out.push_back({"[system]\npacking_fraction = 0.5 0.6\n", "line 2"});
    out.push_back({"[[system]]\nparticles = 500\n", "system"});
    out.push_back({"[system]\nparticles = 501\n", "particles"});                        // not 4k^3
    out.push_back({"[system]\nparticles = 32\npacking_fraction = 0.7\n", "particles"});    // box below 3 d
    out.push_back({"[system]\nstart = \"compressed\"\npacking_fraction = 0.65\n", "packing_fraction"});
    out.push_back({"[dynamics]\nshear_rate = 1\n[run]\nneighbours = \"lists\"\n", "neighbours"});
    out.push_back({"[sample]\nmultitau_points = 15\nmultitau_averaging = 2\n", "multitau_points"});
    out.push_back({"[run]\nproduction = 1e-3\nblocks = 10\n", "blocks"});
    out.push_back({"[sample]\ninterval = 1e-300\n", "interval"});
    out.push_back({"[sample]\nthermo_interval = 1e-12\n", "thermo_interval"});
    out.push_back({"[sample]\nsnapshot_interval = 1e-300\n", "snapshot_interval"});
    out.push_back({"[system]\nparticles = 4000000\npacking_fraction = 0.001\n", "packing_fraction"});
    out.push_back({"[dynamics]\nshear_rate = 100\n[system]\ntemperature = 1e-2\n", "shear_rate"});
    return out;
}

// Item 5 and 6 of the failures found: every generated bad config is refused at once with exit 2,
// a message naming the key (or the line of a syntax error), and nothing written.
TEST_F(EdsimRobustness, TheConfigFuzzerIsRefusedNamingTheKeyWithNothingWritten) {
    const std::vector<Variant> variants = bad_configs();
    ASSERT_GE(variants.size(), 200u);
    std::printf("the fuzzer tries %zu bad configs\n", variants.size());
    int index = 0;
    for (const Variant& v : variants) {
        SCOPED_TRACE("variant " + std::to_string(index) + ":\n" + v.text);
        const fs::path folder = path("v" + std::to_string(index++));
        fs::create_directories(folder);
        const std::string config = (folder / "c.toml").string();
        std::ofstream(config, std::ios::binary) << v.text;
        const Outcome o = edsim({"run", config, "-o", (folder / "r.h5").string()}, 0, 10.0);
        EXPECT_EQ(o.status, 2) << o.error;
        EXPECT_NE(o.error.find(v.named), std::string::npos) << o.error;
        EXPECT_LT(o.seconds, 5.0);
        EXPECT_EQ(extra_files(folder, {"c.toml"}), std::vector<std::string>{});
    }
}

// Item 6: things that are not configs, and outputs that are not files.
TEST_F(EdsimRobustness, PathsThatAreNotConfigsOrOutputFilesAreRefusedBeforeAnyWork) {
    const std::string config = write("c.toml", small_run);
    const std::string fifo = path("fifo").string();
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    fs::create_directories(path("folder"));
    const std::string out = path("r.h5").string();
    struct Case {
        std::vector<std::string> arguments;
        std::string named;
    };
    const std::vector<Case> cases = {
        {{"run", path("folder").string(), "-o", out}, "directory"},
        {{"run", fifo, "-o", out}, "not a regular file"},
        {{"run", "", "-o", out}, "empty"},
        {{"run", path("missing.toml").string(), "-o", out}, "missing.toml"},
        {{"run", config, "-o", ""}, "empty"},
        {{"run", config, "-o", path("folder").string()}, "directory"},
        {{"run", config, "-o", path("folder").string() + "/"}, "directory"},
        {{"run", config, "-o", fifo}, "not a regular file"},
        {{"run", config, "-o", path("no/such/dir/r.h5").string()}, "does not exist"},
        {{"check", fifo}, "not a regular file"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.arguments[1] + " -o " + (c.arguments.size() > 3 ? c.arguments[3] : ""));
        const Outcome o = edsim(c.arguments);
        EXPECT_EQ(o.status, 2) << o.error;
        EXPECT_NE(o.error.find(c.named), std::string::npos) << o.error;
    }
    EXPECT_EQ(extra_files(dir_, {"c.toml", "fifo", "folder", "stderr.txt"}), std::vector<std::string>{});
    struct stat info {};
    ASSERT_EQ(stat(fifo.c_str(), &info), 0);
    EXPECT_TRUE(S_ISFIFO(info.st_mode)) << "the FIFO was replaced";
}

// Item 4: an output that is the config, through the same name or another link to it.
TEST_F(EdsimRobustness, AnOutputThatIsTheConfigIsRefusedAndTheConfigKept) {
    const std::string config = write("same.toml", small_run);
    const std::string link = path("hard.h5").string();
    ASSERT_EQ(::link(config.c_str(), link.c_str()), 0);
    const std::string symlink = path("soft.h5").string();
    ASSERT_EQ(::symlink(config.c_str(), symlink.c_str()), 0);
    for (const std::string& out : {config, link, symlink}) {
        const Outcome o = edsim({"run", config, "-o", out});
        EXPECT_EQ(o.status, 2) << out << ": " << o.error;
    }
    std::ifstream in(config);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), small_run);
}

TEST_F(EdsimRobustness, AConfigNamedAsTheRunsCheckpointIsNotDeleted) {
    const std::string config = write("r.h5.checkpoint", small_run);
    const Outcome o = edsim({"run", config, "-o", path("r.h5").string()});
    EXPECT_EQ(o.status, 2) << o.error;
    EXPECT_TRUE(fs::exists(config));
}

// --------------------------------------------------------------- full disks

void expect_nothing_under_the_final_name(const fs::path& folder) {
    EXPECT_FALSE(fs::exists(folder / "r.h5"));
    EXPECT_FALSE(fs::exists(folder / "r.h5.partial"));
    EXPECT_FALSE(fs::exists(folder / "r.h5.lock"));
}

// Item 1: past a file-size limit (ulimit -f) the run file cannot be written: exit 4, a message
// that names the path and the reason, nothing under the final name, and the checkpoint kept, from
// which a resume without the limit finishes the run with the bytes of an uninterrupted one.
TEST_F(EdsimRobustness, AFileSizeLimitGivesExitFourKeepsTheCheckpointAndTheRunResumes) {
    // One checkpoint, at 60 % of the run: it holds 58 % of the frames, the run file all of them.
    std::string text = small_run;
    text.replace(text.find("checkpoint_interval = 100"), 25, "checkpoint_interval = 120");
    const std::string config = write("c.toml", text);
    const Outcome reference = edsim({"run", config, "-o", path("reference.h5").string(), "-q"});
    ASSERT_EQ(reference.status, 0) << reference.error;
    const auto full_size = fs::file_size(path("reference.h5"));
    fs::create_directories(path("limited"));
    const std::string out = (path("limited") / "r.h5").string();
    // Room for the checkpoint, not for the whole run file.
    const Outcome o = edsim({"run", config, "-o", out, "-q"}, static_cast<rlim_t>(full_size * 9 / 10));
    EXPECT_EQ(o.status, 4) << o.error;
    EXPECT_NE(o.error.find(out), std::string::npos) << o.error;
    EXPECT_NE(o.error.find("larger than this process may write"), std::string::npos) << o.error;
    expect_nothing_under_the_final_name(path("limited"));
    ASSERT_TRUE(fs::exists(out + ".checkpoint")) << o.error;
    const Outcome resumed = edsim({"run", config, "-o", out, "--resume", "-q"});
    ASSERT_EQ(resumed.status, 0) << resumed.error;
    const auto a = common::h5::open_file(path("reference.h5").string()), b = common::h5::open_file(out);
    EXPECT_EQ(common::h5::read_doubles(a, "/particles/all/position/value"),
              common::h5::read_doubles(b, "/particles/all/position/value"));
}

// Item 1 on a real full file system: a tmpfs of 720 KiB, as the failure was found.
TEST_F(EdsimRobustness, AFullDiskGivesExitFourAndNoCorruptFile) {
    const fs::path disk = small_disk("720k");
    if (disk.empty()) GTEST_SKIP() << "cannot mount a tmpfs here (not root or no CAP_SYS_ADMIN); the ulimit test covers it";
    // Snapshots every 0.4 tau make a run file of about 740 kB: the size at which the old writer
    // left a corrupt file under the final name and crashed.
    std::string text = small_run;
    text.replace(text.find("snapshot_interval = 0.1"), 23, "snapshot_interval = 0.03");
    text.replace(text.find("checkpoint_interval = 100"), 25, "checkpoint_interval = 0");
    const std::string config = write("c.toml", text);
    const std::string out = (disk / "r.h5").string();
    const Outcome o = edsim({"run", config, "-o", out, "-q"});
    EXPECT_EQ(o.status, 4) << o.error;
    EXPECT_NE(o.error.find("the disk is full"), std::string::npos) << o.error;
    EXPECT_NE(o.error.find(out), std::string::npos) << o.error;
    expect_nothing_under_the_final_name(disk);
}

// --------------------------------------------------------------- kills and concurrent writers

const std::string long_run = R"([system]
particles = 4000
packing_fraction = 0.5
[run]
equilibration = 5
production = 800
checkpoint_interval = 10
[sample]
correlator = "off"
)";

// Items 3 and 7: while a run lives, a second writer and a resume are refused with exit 5 naming
// the process; once it is killed (SIGKILL, no clean-up), its lock and a stale partial file are
// taken over and the run resumes.
TEST_F(EdsimRobustness, ASecondWriterIsBusyAndAKilledWritersLeftoversAreTakenOver) {
    const std::string config = write("c.toml", long_run);
    const std::string out = path("r.h5").string();
    const auto started = std::chrono::steady_clock::now();
    const pid_t first = spawn({"run", config, "-o", out, "-q"}, path("first.txt"));
    // Wait for its first checkpoint.
    for (int k = 0; k < 200 && !fs::exists(out + ".checkpoint"); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(fs::exists(out + ".checkpoint"));
    for (const bool resume : {false, true}) {
        std::vector<std::string> arguments = {"run", config, "-o", out, "-q"};
        if (resume) arguments.push_back("--resume");
        const Outcome second = edsim(arguments);
        EXPECT_EQ(second.status, 5) << second.error;
        EXPECT_NE(second.error.find("being written by process " + std::to_string(first)), std::string::npos)
            << second.error;
    }
    kill(first, SIGKILL);  // our own child, by its pid
    const Outcome killed = wait_for(first, path("first.txt"), started);
    EXPECT_EQ(killed.status, 128 + SIGKILL);
    write("r.h5.partial", "the half-written file of a writer that died");
    const Outcome resumed = edsim({"run", config, "-o", out, "--resume", "-q"});
    EXPECT_EQ(resumed.status, 0) << resumed.error;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_EQ(extra_files(dir_, {"c.toml", "r.h5", "first.txt", "stderr.txt"}), std::vector<std::string>{});
}

// Item 10: a failed run (inelastic collapse, exit 3) removes its checkpoint, so a plain rerun
// is not sent to --resume; and a leftover checkpoint's message says what to run or delete.
TEST_F(EdsimRobustness, AFailedRunLeavesNoCheckpointAndMessagesSayWhatToDo) {
    const std::string config = write("c.toml", R"([system]
particles = 500
packing_fraction = 0.5
[dynamics]
restitution = 0.1
[run]
equilibration = 0
production = 1e5
checkpoint_interval = 1
[sample]
correlator = "off"
)");
    const std::string out = path("r.h5").string();
    const Outcome collapsed = edsim({"run", config, "-o", out, "-q"});
    ASSERT_EQ(collapsed.status, 3) << collapsed.error;
    EXPECT_NE(collapsed.error.find("inelastic collapse"), std::string::npos);
    EXPECT_FALSE(fs::exists(out + ".checkpoint"));
    expect_nothing_under_the_final_name(dir_);

    const std::string ok = write("ok.toml", small_run);
    write("r.h5.checkpoint", "left over");
    const Outcome blocked = edsim({"run", ok, "-o", out, "-q"});
    EXPECT_EQ(blocked.status, 2);
    EXPECT_NE(blocked.error.find("--resume"), std::string::npos) << blocked.error;
    EXPECT_NE(blocked.error.find("delete " + out + ".checkpoint"), std::string::npos) << blocked.error;
}

// Item 5's last part: an elastic run is never told to raise its restitution; an inelastic one is.
TEST(CollapseMessage, AdvisesRaisingOnlyARestitutionBelowOne) {
    const std::string elastic = edmd::rapid_collisions_message(3, 10, 1e-9, "1.5", 1.0);
    EXPECT_EQ(elastic.find("raise [dynamics] restitution"), std::string::npos) << elastic;
    EXPECT_NE(elastic.find("not inelastic collapse"), std::string::npos) << elastic;
    const std::string inelastic = edmd::rapid_collisions_message(3, 10, 1e-9, "1.5", 0.5);
    EXPECT_NE(inelastic.find("raise [dynamics] restitution"), std::string::npos) << inelastic;
    EXPECT_NE(inelastic.find("sphere 3"), std::string::npos) << inelastic;
}

// --------------------------------------------------------------- what other tools see

// The sheared box: the tilt lies in (-L/2, L/2], and position + image . edges is the continuous
// trajectory: between snapshots 0.05 tau apart no sphere moves more than a few d.
TEST_F(EdsimRobustness, TheShearedBoxTiltIsReducedAndTheTrajectoryStaysContinuous) {
    const std::string config = write("c.toml", R"([system]
particles = 500
packing_fraction = 0.5
[dynamics]
restitution = 0.9
shear_rate = 1
[run]
equilibration = 20
production = 400
[sample]
correlator = "off"
snapshot_interval = 0.05
)");
    const std::string out = path("r.h5").string();
    ASSERT_EQ(edsim({"run", config, "-o", out, "-q"}).status, 0);
    const auto file = common::h5::open_file(out);
    std::vector<hsize_t> dims;
    const auto positions = common::h5::read_doubles(file, "/particles/all/position/value", &dims);
    const auto edges = common::h5::read_doubles(file, "/particles/all/box/edges/value");
    const auto images = common::h5::read_int64s(file, "/particles/all/image/value");
    const std::size_t frames = dims[0], n = dims[1];
    ASSERT_GT(frames, 100u);
    const double L = edges[0];
    double largest_tilt = 0;
    std::vector<double> previous;
    for (std::size_t f = 0; f < frames; ++f) {
        const double* e = &edges[9 * f];
        const double tilt = e[3];
        EXPECT_GT(tilt, -0.5 * L - 1e-12);
        EXPECT_LE(tilt, 0.5 * L + 1e-12);
        largest_tilt = std::max(largest_tilt, std::abs(tilt));
        std::vector<double> unwrapped(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const double* p = &positions[3 * (f * n + i)];
            const std::int64_t* im = &images[3 * (f * n + i)];
            unwrapped[3 * i] = p[0] + im[0] * L + im[1] * tilt;
            unwrapped[3 * i + 1] = p[1] + im[1] * L;
            unwrapped[3 * i + 2] = p[2] + im[2] * L;
        }
        if (!previous.empty()) {
            for (std::size_t c = 0; c < unwrapped.size(); ++c) {
                ASSERT_LT(std::abs(unwrapped[c] - previous[c]), 3.0) << "frame " << f << ", sphere " << c / 3;
            }
        }
        previous = unwrapped;
    }
    EXPECT_GT(largest_tilt, 0.25 * L) << "the run should have sheared the box through a good part of its length";
}

// Progress lines where stderr is not a terminal (nohup, sbatch, make -j): one at the first report
// and one at each phase change, naming the run; with --quiet none, only the summary.
TEST_F(EdsimRobustness, ProgressLinesNameTheRunOffATerminalAndQuietSilencesThem) {
    std::string text = small_run;
    text.replace(text.find("equilibration = 5"), 17, "equilibration = 400");
    const std::string config = write("c.toml", text);
    const Outcome loud = edsim({"run", config, "-o", path("a.h5").string()});
    ASSERT_EQ(loud.status, 0);
    EXPECT_NE(loud.error.find(path("a.h5").string() + ": equilibration"), std::string::npos) << loud.error;
    EXPECT_NE(loud.error.find(path("a.h5").string() + ": production"), std::string::npos) << loud.error;
    EXPECT_EQ(loud.error.find('\r'), std::string::npos);
    const Outcome quiet = edsim({"run", config, "-o", path("b.h5").string(), "--quiet"});
    ASSERT_EQ(quiet.status, 0);
    EXPECT_EQ(quiet.error.find(path("b.h5").string() + ": production"), std::string::npos) << quiet.error;
    EXPECT_NE(quiet.error.find("collisions in"), std::string::npos) << quiet.error;
}

// Item 11: a rate that falls far below its best is called out in the progress line, with an ETA
// from the recent rate (the freely cooling TC run went from 1.7e6 to 1.2e5 collisions/s silently).
TEST(ProgressReporter, ASlowdownIsReportedAndTheEtaFollowsTheRecentRate) {
    edmd::ProgressReporter reporter("x.h5", 1000, 1000000, false, 1.0);
    testing::internal::CaptureStderr();
    reporter.update(100, 1e-4);         // the first line: equilibration
    reporter.update(1000000 / 10, 1.0);  // 1e5/s
    reporter.update(200000, 2.0);        // 1e5/s
    reporter.update(210000, 3.0);        // 1e4/s: ten times slower
    const std::string text = testing::internal::GetCapturedStderr();
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 4u) << text;
    EXPECT_NE(lines[0].find("x.h5: equilibration"), std::string::npos) << lines[0];
    EXPECT_NE(lines[1].find("x.h5: production"), std::string::npos) << lines[1];
    EXPECT_EQ(lines[2].find("SLOWING"), std::string::npos) << lines[2];
    EXPECT_NE(lines[3].find("SLOWING: 10x"), std::string::npos) << lines[3];
    // ETA from the last second's 1e4/s: (1e6 - 2.1e5) / 1e4 = 79 s.
    EXPECT_NE(lines[3].find("ETA 79 s"), std::string::npos) << lines[3];
}

TEST_F(EdsimRobustness, VersionNamesTheCommand) {
    const Outcome o = edsim({"--version"});
    EXPECT_EQ(o.status, 0);
    EXPECT_EQ(o.error.rfind("edsim ", 0), 0u) << o.error;
    EXPECT_GT(o.error.size(), std::string("edsim \n").size());
}

}  // namespace
