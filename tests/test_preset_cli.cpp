// The contract of edpreset against hostile and mistaken presets, run as a user (or make) runs it:
// a string that could change the make fragment is refused (exit 2, naming the key, nothing
// written) and make never runs its payload; a run named twice is refused naming both sources;
// --help, --version and wrong arguments; writes that are atomic, checked and done only when the
// text changes; and bad paths, types and keys. Every file lives in the test's own mkdtemp folder.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tools_version.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status = -1;
    std::string out, err;
};

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The payloads: make and shell syntax a preset string must never carry into preset.mk (edpreset
// itself runs nothing, so MARK here is only a word; MakeNeverRunsThePayload watches a marker).
const std::vector<std::string>& payloads() {
    static const std::vector<std::string> list = {
        "$(shell touch MARK)", "x$(shell touch MARK)", "`touch MARK`", "a;touch MARK", "a\n$(shell touch MARK)",
        "a b", "$$(shell touch MARK)", "a#b", "a%b", "a:b", "a=b", "a\\b", "a\tb", "a'b", "a\"b", "a|b", "a&b",
        "a>b", "a*b", "a,b", "", "-a", ".hidden"};
    return list;
}

// Names that are harmless inside a longer run name, but not as a whole name (or base path:
// ".toml" and ".hidden.toml" are fine file names).
bool refused_in(const std::string& payload, const std::string& field) {
    if (payload == "-a") return field != "label" && field != "value";
    if (payload == ".hidden") return field != "label" && field != "value" && field != "base";
    if (payload.empty()) return field != "base";
    return true;
}

// `text` as a TOML basic string (quotes, backslashes and control characters escaped).
std::string toml_string(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\')
            out += std::string("\\") + c;
        else if (c == '\n')
            out += "\\n";
        else if (c == '\t')
            out += "\\t";
        else
            out += c;
    }
    return out + "\"";
}

// A valid preset with one field of each kind that reaches the make fragment; `field` (if not
// empty) is replaced by `value`.
std::string preset_text(const std::string& field, const std::string& value) {
    std::map<std::string, std::string> f = {{"base", ""},   {"run", "a"},    {"sweep", "s"}, {"label", "n"},
                                            {"value", "fcc"}, {"figure", "fig3a"}, {"member", "a"}};
    if (!field.empty()) f[field] = value;
    std::string text;
    if (!f["base"].empty()) text += "base = " + toml_string(f["base"]) + "\n";
    text += "[defaults.system]\nparticles = 108\n";
    text += "[runs." + toml_string(f["run"]) + "]\nrun.seed = 1\n";
    text += "[sweeps." + toml_string(f["sweep"]) + ".vary]\n" + toml_string(f["label"]) +
            " = { key = \"system.start\", values = [" + toml_string(f["value"]) + "] }\n";
    text += "[figures." + toml_string(f["figure"]) + "]\nsets = [" + toml_string(f["member"]) + "]\ntables = [\"vacf\"]\n";
    text += "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n";
    return text;
}

// The key each field's message must name.
const std::map<std::string, std::string> field_keys = {
    {"base", "base"},           {"run", "runs"},         {"sweep", "sweeps"},          {"label", "sweeps.s.vary"},
    {"value", "sweeps.s.vary.n"}, {"figure", "figures"}, {"member", "figures.fig3a.sets"}};

class Preset : public ::testing::Test {
protected:
    void SetUp() override {
        char pattern[] = "/tmp/edpreset-test-XXXXXX";
        ASSERT_NE(::mkdtemp(pattern), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& text) {
        const fs::path path = dir_ / name;
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    // Runs `program` with `arguments` (no shell), capturing its output in the test's folder.
    Outcome run_program(const std::string& program, const std::vector<std::string>& arguments) {
        const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / "stderr.txt").string();
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        std::vector<std::string> words{program};
        words.insert(words.end(), arguments.begin(), arguments.end());
        std::vector<char*> argv;
        for (auto& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        pid_t pid = 0;
        Outcome outcome;
        if (posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ) == 0) {
            int raw = 0;
            ::waitpid(pid, &raw, 0);
            outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        }
        posix_spawn_file_actions_destroy(&actions);
        outcome.out = read_text(out);
        outcome.err = read_text(err);
        return outcome;
    }

    // Writes a valid preset named `payload`.toml (where a file can bear that name) and returns
    // that name, the value of a hostile base.
    std::string write_base(const std::string& payload) {
        const std::string name = payload + ".toml";
        if (name.find('/') == std::string::npos) write(name, preset_text("", ""));
        return name;
    }

    Outcome edpreset(const std::vector<std::string>& arguments) { return run_program(EDPRESET_BINARY, arguments); }
    Outcome edpreset(const fs::path& preset, const fs::path& out) { return edpreset({preset.string(), out.string()}); }

    // Expects edpreset to refuse `preset` with exit 2, a message holding every one of `needles`,
    // and to write nothing at all into `out`.
    void expect_refused(const fs::path& preset, const std::vector<std::string>& needles, const std::string& what) {
        const fs::path out = dir_ / "out";
        fs::remove_all(out);
        const Outcome o = edpreset(preset, out);
        EXPECT_EQ(o.status, 2) << what << "\n" << o.err;
        for (const auto& needle : needles) EXPECT_NE(o.err.find(needle), std::string::npos) << what << ": no '" << needle << "' in: " << o.err;
        EXPECT_FALSE(fs::exists(out)) << what << ": a refused preset wrote " << out;
    }

    fs::path dir_;
};

TEST_F(Preset, ValidPresetWritesConfigsFragmentAndLadders) {
    const fs::path preset = write("good.toml", preset_text("", ""));
    const Outcome o = edpreset(preset, dir_ / "out");
    ASSERT_EQ(o.status, 0) << o.err;
    EXPECT_TRUE(fs::exists(dir_ / "out/configs/a.toml"));
    EXPECT_TRUE(fs::exists(dir_ / "out/configs/s-nfcc.toml"));
    EXPECT_TRUE(fs::exists(dir_ / "out/ladders.tsv"));
    EXPECT_NE(read_text(dir_ / "out/preset.mk").find("PRESET_RUNS := a s-nfcc\n"), std::string::npos);
}

// A run with replicas: K configs <run>-r<k> of seeds seed*1000 + k (seed from the defaults when the
// run has none), the set listed with its members, its pooling, and sets.tsv naming each run's set.
TEST_F(Preset, ReplicasBecomeRunsPooledUnderTheirSet) {
    const fs::path preset = write("replicas.toml", "[defaults.system]\nparticles = 108\n[defaults.run]\nseed = 7\n"
                                                   "[runs.a]\nreplicas = 12\nfluid_only = true\njackknife = \"runs\"\n"
                                                   "[runs.b]\nrun.seed = 3\nreplicas = 2\n[runs.c]\nrun.seed = 9\n"
                                                   "[figures.f]\nsets = [\"a\", \"c\"]\ntables = [\"vacf\", \"fit-tail\"]\n"
                                                   "[figures.g]\nscript = \"fig3a\"\npreset_tables = [\"tails\"]\n"
                                                   "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n"
                                                   "elastic_tail_by_set = { b = [2.5, 7.0] }\n");
    const Outcome o = edpreset(preset, dir_ / "out");
    ASSERT_EQ(o.status, 0) << o.err;
    for (int k = 1; k <= 12; ++k) {
        const std::string name = std::string("a-r") + (k < 10 ? "0" : "") + std::to_string(k);
        const std::string config = read_text(dir_ / "out/configs" / (name + ".toml"));
        EXPECT_NE(config.find("seed = " + std::to_string(7000 + k) + "\n"), std::string::npos) << name << ":\n" << config;
        EXPECT_EQ(config.find("replicas ="), std::string::npos) << "the pooling keys are not config keys:\n" << config;
        EXPECT_EQ(config.find("fluid_only"), std::string::npos) << config;
    }
    EXPECT_NE(read_text(dir_ / "out/configs/b-r2.toml").find("seed = 3002\n"), std::string::npos);
    EXPECT_NE(read_text(dir_ / "out/configs/c.toml").find("seed = 9\n"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir_ / "out/configs/a.toml"));
    const std::string mk = read_text(dir_ / "out/preset.mk");
    for (const char* line : {"PRESET_SETS := a b c\n", "PRESET_MEMBERS_b := b-r1 b-r2\n", "PRESET_FLUID_ONLY := a\n",
                             "PRESET_JACKKNIFE_RUNS := a\n", "PRESET_FIGURE_f := a c\n", "PRESET_FIGURE_SCRIPT_f := f\n",
                             "PRESET_FIGURE_TABLES_f := vacf fit-tail\n", "PRESET_FIGURE_PRESET_TABLES_f := \n",
                             "PRESET_FIGURE_SCRIPT_g := fig3a\n", "PRESET_FIGURE_PRESET_TABLES_g := tails\n",
                             "PRESET_FIGURES := f g\n", "PRESET_ELASTIC_TAIL := 0.3:3.0\n",
                             "PRESET_ELASTIC_TAIL_b := 2.5:7.0\n"})
        EXPECT_NE(mk.find(line), std::string::npos) << "no '" << line << "' in:\n" << mk;
    EXPECT_NE(mk.find("PRESET_RUNS := a-r01 a-r02 "), std::string::npos) << mk;
    EXPECT_EQ(mk.find("PRESET_MEMBERS_c"), std::string::npos) << "a run without replicas is its own set:\n" << mk;
    const std::string sets = read_text(dir_ / "out/sets.tsv");
    EXPECT_NE(sets.find("a-r12\ta\nb-r1\tb\nb-r2\tb\nc\tc\n"), std::string::npos) << sets;
}

// Every field that reaches preset.mk, with every payload: exit 2, the key named, nothing written.
// A base named by a payload exists, so that only the name can be at fault.
TEST_F(Preset, HostileStringInAnyMakeFieldIsRefused) {
    int tried = 0;
    for (const auto& [field, key] : field_keys)
        for (const std::string& payload : payloads()) {
            if (!refused_in(payload, field)) continue;
            const std::string value = field == "base" ? write_base(payload) : payload;
            expect_refused(write("evil.toml", preset_text(field, value)), {"evil.toml", key}, field + " = " + payload);
            ++tried;
        }
    RecordProperty("hostile_inputs", tried);
}

// The preset's own path goes into the fragment (PRESET_SOURCES, its comment line) as well.
TEST_F(Preset, HostilePresetPathIsRefused) {
    for (const std::string name : {"x$(shell id).toml", "x`id`.toml", "x;id.toml", "x y.toml", "x\nid.toml", "x#y.toml",
                                   "x%y.toml", "x:y.toml", "x=y.toml", "x\\y.toml", "x$$y.toml"}) {
        const fs::path preset = write(name, preset_text("", ""));
        expect_refused(preset, {"path"}, "preset path " + name);
    }
}

// The make case: `make` on a hostile preset (which runs edpreset and then reads the fragment)
// fails, and the payload never runs. The payload names the marker through a make variable, so
// that a base file of that name can exist (as in the exploit: base = "$(shell id>PWNED).toml").
TEST_F(Preset, MakeNeverRunsThePayload) {
    const std::string mark = (dir_ / "marker").string();
    for (const auto& [field, key] : field_keys)
        for (const std::string& payload : {std::string("$(shell touch $(MARK))"), std::string("x$$(shell touch $(MARK))"),
                                           std::string("a\n$(shell touch $(MARK))"), std::string("`touch $(MARK)`")}) {
            const std::string value = field == "base" ? write_base(payload) : payload;
            const fs::path preset = write("evil.toml", preset_text(field, value));
            const fs::path out = dir_ / "out";
            fs::remove_all(out);
            const Outcome o = run_program("make", {"-C", SOURCE_DIR, "--no-print-directory", "SKIP_BUILD=1",
                                                   "BUILD=" BUILD_DIR, "OUT=" + out.string(), "PRESET=evil",
                                                   "PRESET_FILE=" + preset.string(), "MARK=" + mark,
                                                   (out / "evil/preset.mk").string()});
            EXPECT_NE(o.status, 0) << field << " = " << payload << ": make accepted the preset";
            EXPECT_FALSE(fs::exists(mark)) << field << " = " << payload << ": make ran the payload\n" << o.err;
            fs::remove(mark);
        }
}

TEST_F(Preset, RunNamedByRunsAndBySweepIsRefused) {
    const fs::path preset = write("dup.toml", "[runs.s-n1]\nrun.seed = 1\n"
                                              "[sweeps.s.vary]\nn = { key = \"run.seed\", values = [1] }\n"
                                              "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n");
    expect_refused(preset, {"dup.toml", "run s-n1 comes from [runs] and from sweep s"}, "[runs] and a sweep");
}

TEST_F(Preset, RunNamedByTwoSweepsIsRefused) {
    // x + y-z1 and x-y + z1 both give x-y-z1.
    const fs::path preset = write("dup.toml", "[sweeps.x.vary]\ny-z = { key = \"run.seed\", values = [1] }\n"
                                              "[sweeps.x-y.vary]\nz = { key = \"run.seed\", values = [1] }\n"
                                              "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n");
    expect_refused(preset, {"dup.toml", "run x-y-z1 comes from sweep x and from sweep x-y"}, "two sweeps");
}

TEST_F(Preset, RunNamedTwiceByOneGridIsRefused) {
    const fs::path preset = write("dup.toml", "[sweeps.s.vary]\nn = { key = \"run.seed\", values = [1, 1] }\n"
                                              "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n");
    expect_refused(preset, {"dup.toml", "sweeps.s.vary", "repeats run s-n1"}, "one grid");
}

TEST_F(Preset, HelpVersionAndWrongArguments) {
    const Outcome help = edpreset({"--help"});
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.out.find("preset"), std::string::npos) << help.out;
    const Outcome version = edpreset({"--version"});
    EXPECT_EQ(version.status, 0);
    EXPECT_EQ(version.out, "edpreset " + common::tools_version() + "\n");
    const fs::path preset = write("good.toml", preset_text("", ""));
    for (const auto& arguments : std::vector<std::vector<std::string>>{
             {}, {preset.string()}, {preset.string(), (dir_ / "out").string(), "extra"},
             {"--colour", preset.string(), (dir_ / "out").string()}}) {
        const Outcome o = edpreset(arguments);
        EXPECT_EQ(o.status, 2) << arguments.size() << " arguments: " << o.err;
        EXPECT_FALSE(fs::exists(dir_ / "out"));
    }
}

// A config is rewritten only when its text changes; no .partial or .lock file is left.
TEST_F(Preset, RewritesOnlyWhatChanged) {
    const fs::path preset = write("good.toml", preset_text("", ""));
    ASSERT_EQ(edpreset(preset, dir_ / "out").status, 0);
    const auto old_time = fs::file_time_type::clock::now() - std::chrono::hours(1);
    for (const auto& entry : fs::recursive_directory_iterator(dir_ / "out"))
        if (entry.is_regular_file()) fs::last_write_time(entry.path(), old_time);
    write("good.toml", preset_text("value", "compressed"));
    ASSERT_EQ(edpreset(preset, dir_ / "out").status, 0);
    EXPECT_EQ(fs::last_write_time(dir_ / "out/configs/a.toml"), old_time) << "an unchanged config was rewritten";
    EXPECT_NE(fs::last_write_time(dir_ / "out/configs/s-ncompressed.toml"), old_time);
    for (const auto& entry : fs::recursive_directory_iterator(dir_ / "out")) {
        const std::string name = entry.path().filename().string();
        EXPECT_FALSE(name.ends_with(".partial") || name.ends_with(".lock")) << "left behind: " << entry.path();
    }
}

// A write that fails is exit 4 with a message naming the file, and preset.mk is not written. (The
// partial file's name is taken by a directory: the one failure a root process cannot write past.)
TEST_F(Preset, FailedWriteIsExitFour) {
    const fs::path preset = write("good.toml", preset_text("", ""));
    fs::create_directories(dir_ / "out/configs/a.toml.partial");
    const Outcome o = edpreset(preset, dir_ / "out");
    EXPECT_EQ(o.status, 4) << o.err;
    EXPECT_NE(o.err.find("configs/a.toml"), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "out/preset.mk"));
}

// Several edpreset processes on one output directory at once: each succeeds and the files are
// exactly those of one process alone.
TEST_F(Preset, ConcurrentWritersAgree) {
    std::string text = preset_text("", "");
    text += "[sweeps.big.vary]\nseed = { key = \"run.seed\", values = [";
    for (int k = 0; k < 60; ++k) text += (k ? ", " : "") + std::to_string(k);
    text += "] }\n";
    const fs::path preset = write("many.toml", text);
    ASSERT_EQ(edpreset(preset, dir_ / "alone").status, 0);
    for (int round = 0; round < 3; ++round) {
        fs::remove_all(dir_ / "shared");
        std::vector<pid_t> pids(4);
        for (pid_t& pid : pids) {
            std::vector<std::string> words{EDPRESET_BINARY, preset.string(), (dir_ / "shared").string()};
            std::vector<char*> argv;
            for (auto& word : words) argv.push_back(word.data());
            argv.push_back(nullptr);
            ASSERT_EQ(posix_spawn(&pid, EDPRESET_BINARY, nullptr, nullptr, argv.data(), environ), 0);
        }
        for (const pid_t pid : pids) {
            int raw = 0;
            ::waitpid(pid, &raw, 0);
            EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << "round " << round;
        }
        std::size_t files = 0;
        for (const auto& entry : fs::recursive_directory_iterator(dir_ / "shared")) {
            if (!entry.is_regular_file()) continue;
            ++files;
            const fs::path relative = fs::relative(entry.path(), dir_ / "shared");
            EXPECT_EQ(read_text(entry.path()), read_text(dir_ / "alone" / relative)) << relative;
        }
        EXPECT_EQ(files, 65u) << "62 configs, ladders.tsv, sets.tsv and preset.mk, nothing else";
    }
}

TEST_F(Preset, BadPathsAreRefused) {
    expect_refused(dir_ / "missing.toml", {"missing.toml", "no such preset file"}, "a missing preset");
    fs::create_directories(dir_ / "folder.toml");
    expect_refused(dir_ / "folder.toml", {"folder.toml", "directory"}, "a directory as preset");
    const std::string good = preset_text("", "");
    expect_refused(write("a.toml", "base = \"none.toml\"\n" + good), {"none.toml", "no such preset file", "a.toml"},
                   "a missing base");
    expect_refused(write("b.toml", "base = \"folder.toml\"\n" + good), {"folder.toml", "directory"}, "a directory as base");
    expect_refused(write("c.toml", "base = \"../c.toml\"\n" + good), {"c.toml", "base", "'..'"}, "a base outside");
    expect_refused(write("d.toml", "base = \"/etc/d.toml\"\n" + good), {"d.toml", "base"}, "an absolute base");
    if (::geteuid() != 0) {
        const fs::path locked = write("locked.toml", good);
        fs::permissions(locked, fs::perms::none);
        expect_refused(locked, {"locked.toml", "not readable"}, "an unreadable preset");
    }
    // An output directory that is a file: refused, the file left as it was.
    const fs::path preset = write("good.toml", good);
    write("file", "keep\n");
    const Outcome o = edpreset(preset, dir_ / "file");
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_NE(o.err.find("not a directory"), std::string::npos) << o.err;
    EXPECT_EQ(read_text(dir_ / "file"), "keep\n");
}

TEST_F(Preset, WrongTypesAndUnknownKeysAreRefused) {
    const std::string runs = "[runs.a]\nrun.seed = 1\n";
    const std::string fits = "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\n";
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"defaults = 3\n" + runs + fits, {"defaults"}},
        {"runs = 3\n[sweeps.s.vary]\nn = { key = \"run.seed\", values = [1] }\n" + fits, {"runs"}},
        {"figures = 3\n" + runs + fits, {"figures"}},
        {"fits = 3\n" + runs, {"fits"}},
        {"sweeps = 3\n" + runs + fits, {"sweeps"}},
        {"description = 3\n" + runs + fits, {"description"}},
        {"report = \"yes\"\n" + runs + fits, {"report"}},
        {"base = 3\n" + runs + fits, {"base"}},
        {"colour = 1\n" + runs + fits, {"colour"}},
        {runs + "[sweeps.s]\nsettings = 3\nvary.n = { key = \"run.seed\", values = [1] }\n" + fits, {"sweeps.s.settings"}},
        {runs + "[sweeps.s]\ncolour = 1\nvary.n = { key = \"run.seed\", values = [1] }\n" + fits, {"sweeps.s", "colour"}},
        {runs + "[sweeps.s.vary]\nn = { key = \"run.seed\", values = [1], colour = 1 }\n" + fits, {"sweeps.s.vary.n", "colour"}},
        {runs + "[sweeps.s.vary]\nn = { key = \"run.seed\", values = [[1]] }\n" + fits, {"sweeps.s.vary.n"}},
        {runs + "[figures]\nfig3a = [\"a\"]\n" + fits, {"figures.fig3a", "must be a table"}},
        {runs + "[figures.fig3a]\nsets = [3]\ntables = [\"vacf\"]\n" + fits, {"figures.fig3a.sets"}},
        {runs + "[figures.fig3a]\nsets = [\"a\"]\n" + fits, {"figures.fig3a", "names no table"}},
        {runs + "[figures.fig3a]\nsets = [\"a\"]\ntables = [\"vacfs\"]\n" + fits, {"figures.fig3a.tables", "no table of a set"}},
        {"shows = \"methods\"\n" + runs + fits, {"shows", "list of preset names"}},
        {runs + "[figures.fig3a]\ntables = [\"vacf\"]\n" + fits, {"figures.fig3a.tables are per set"}},
        {runs + "[figures.fig3a]\nsets = [\"a\"]\ntables = [\"vacf\"]\ncolour = 1\n" + fits, {"figures.fig3a.colour"}},
        {runs + "[figures.fig3a]\nsets = [\"a\"]\ntables = [\"vacf\"]\nscript = \"../x\"\n" + fits, {"figures.fig3a.script"}},
        {runs + "[fits]\nelastic_tail = [0.3, 3.0]\nsheared_tail_below = 0.1\ncolour = 1\n", {"fits.colour"}},
        {runs + "[fits]\nelastic_tail = [0.3, inf]\nsheared_tail_below = 0.1\n", {"fits.elastic_tail"}},
        {runs + fits + "elastic_tail_by_set = 3\n", {"fits.elastic_tail_by_set", "set = [t1, t2]"}},
        {runs + fits + "elastic_tail_by_set = { b = [1.0, 2.0] }\n", {"fits.elastic_tail_by_set.b", "names a set"}},
        {runs + fits + "elastic_tail_by_set = { a = [2.0, 1.0] }\n", {"fits.elastic_tail_by_set.a", "0 < t1 < t2"}},
        {"[runs.a]\nrun.\"seed = 5\\nparticles\" = 1\n" + fits, {"runs.a", "config key"}},
        {"[runs.a]\n\"run]\\n[system\".seed = 1\n" + fits, {"runs.a", "config key"}},
        {"[runs.a]\nrun.seed = [1]\n" + fits, {"runs.a: run.seed"}},
        {"[runs.a]\nrun = 3\n" + fits, {"runs.a", "run"}},
        // The pooling keys of a run.
        {"[runs.a]\nrun.seed = 1\nreplicas = 1\n" + fits, {"runs.a.replicas", "2 .. 999"}},
        {"[runs.a]\nrun.seed = 1\nreplicas = 1000\n" + fits, {"runs.a.replicas", "2 .. 999"}},
        {"[runs.a]\nrun.seed = 1\nreplicas = 2.5\n" + fits, {"runs.a.replicas"}},
        {"[runs.a]\nrun.seed = 1\nreplicas = \"5\"\n" + fits, {"runs.a.replicas"}},
        {"[runs.a]\nreplicas = 3\n" + fits, {"runs.a.replicas needs run.seed"}},
        {"[runs.a]\nrun.seed = 4294968\nreplicas = 3\n" + fits, {"runs.a.replicas needs run.seed", "0 .. 4294967"}},
        {"[runs.a]\nrun.seed = 1\nfluid_only = 1\n" + fits, {"runs.a.fluid_only"}},
        {"[runs.a]\nrun.seed = 1\njackknife = \"seeds\"\n" + fits, {"runs.a.jackknife", "\"blocks\" or \"runs\""}},
        {"[runs.a]\nrun.seed = 1\nreplicas = 2\n[runs.a-r1]\nrun.seed = 2\n" + fits, {"run a-r1 comes from replica 1 of [runs] a and from [runs]"}},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const std::string name = "bad" + std::to_string(k) + ".toml";
        std::vector<std::string> needles = cases[k].second;
        needles.push_back(name);
        expect_refused(write(name, cases[k].first), needles, cases[k].first);
    }
}

}  // namespace
