// `edstat` as a user runs it: tables from real run files, and bad input refused with exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "table_reader.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& command, std::string* err = nullptr) {
    const fs::path err_file = fs::temp_directory_path() / ("edstat_test_stderr_" + std::to_string(getpid()) + ".txt");
    const int raw = std::system((command + " 2> " + err_file.string()).c_str());
    if (err) {
        std::ifstream in(err_file);
        std::stringstream s;
        s << in.rdbuf();
        *err = s.str();
    }
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The output read back with the analysis' own table reader, addressed by column name.
struct Rows {
    analysis::ReadTable table;
    std::vector<std::string>& names = table.columns;
    std::vector<std::vector<double>>& rows = table.rows;
    double at(std::size_t row, const std::string& column) const {
        for (std::size_t c = 0; c < table.columns.size(); ++c)
            if (table.columns[c] == column) return table.rows.at(row).at(c);
        throw std::runtime_error("no column " + column);
    }
};

Rows read_table(const fs::path& path) { return Rows{analysis::read_table(path.string())}; }

class Edstat : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // One directory per test process: CTest runs the tests of this suite in parallel processes.
        dir_ = fs::temp_directory_path() / ("edstat_tests_" + std::to_string(getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // Two seeds of one elastic state point at rest, and one run without correlators.
        // For the summary: a melted fluid of 500 and a superheated FCC crystal of 500.
        for (const auto& [name, seed, correlator] : {std::tuple{"a", 1, "multitau"}, std::tuple{"b", 2, "multitau"},
                                                      std::tuple{"quiet", 3, "off"}, std::tuple{"fluid", 4, "off"},
                                                      std::tuple{"crystal", 5, "off"}}) {
            const std::string n = std::string(name) == "fluid" || std::string(name) == "crystal" ? "500" : "108";
            const std::string phi = std::string(name) == "crystal" ? "0.55" : "0.3";
            const std::string length = std::string(name) == "fluid" || std::string(name) == "crystal"
                                           ? "equilibration = 300\nproduction = 500\n"
                                           : "equilibration = 100\nproduction = 3000\n";
            std::ofstream(dir_ / (std::string(name) + ".toml"))
                << "[system]\nparticles = " << n << "\npacking_fraction = " << phi << "\n[run]\n" << length
                << "blocks = 20\nseed = " << seed << "\n[sample]\ninterval = 0.025\ncorrelator = \"" << correlator << "\"\n";
            const std::string command = std::string(EDSIM_BINARY) + " run " + (dir_ / (std::string(name) + ".toml")).string() +
                                        " -o " + (dir_ / (std::string(name) + ".h5")).string();
            ASSERT_EQ(run(command), 0) << command;
        }
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};

fs::path Edstat::dir_;

std::string edstat(const std::string& arguments) { return std::string(EDSTAT_BINARY) + " " + arguments; }

}  // namespace

TEST_F(Edstat, VacfStartsAtOneAndIsIsotropicAtRest) {
    const fs::path table = dir_ / "vacf.tsv";
    ASSERT_EQ(run(edstat("vacf " + (dir_ / "a.h5").string() + " " + (dir_ / "b.h5").string() + " -o " + table.string())), 0);
    const Rows t = read_table(table);
    ASSERT_GT(t.rows.size(), 40u);
    for (const char* c : {"psi", "psi_xx", "psi_yy", "psi_zz", "psi_xz"}) EXPECT_EQ(t.at(0, c), 1.0) << c;
    EXPECT_EQ(t.at(0, "t"), 0.0);
    // At rest the three directions are equivalent: within 4.5 combined errors at every lag up to 2τ.
    // With 40 jackknife blocks (t distribution, 39 dof) a false alarm among the ~150 comparisons
    // has odds of about 1 %.
    int compared = 0;
    for (std::size_t r = 1; r < t.rows.size() && t.at(r, "t") <= 2.0; ++r) {
        for (const auto& [a, b] : {std::pair{"psi_xx", "psi_yy"}, std::pair{"psi_yy", "psi_zz"}, std::pair{"psi_xx", "psi_zz"}}) {
            const double sigma = std::hypot(t.at(r, std::string(a) + "_err"), t.at(r, std::string(b) + "_err"));
            EXPECT_LT(std::fabs(t.at(r, a) - t.at(r, b)), 4.5 * sigma) << a << " vs " << b << " at t = " << t.at(r, "t");
            ++compared;
        }
    }
    EXPECT_GT(compared, 60);
    // Elastic runs are scaled by the Enskog mean free time.
    EXPECT_NE(std::find(t.names.begin(), t.names.end(), "t_over_tE"), t.names.end());
}

TEST_F(Edstat, IdenticalInputGivesIdenticalBytes) {
    for (const char* kind : {"vacf", "msd", "summary", "q6"}) {
        const fs::path one = dir_ / (std::string(kind) + "_1.tsv"), two = dir_ / (std::string(kind) + "_2.tsv");
        const std::string inputs = (dir_ / "a.h5").string() + " ";
        ASSERT_EQ(run(edstat(std::string(kind) + " " + inputs + "-o " + one.string())), 0);
        fs::copy_file(one, two, fs::copy_options::overwrite_existing);
        ASSERT_EQ(run(edstat(std::string(kind) + " " + inputs + "-o " + one.string())), 0);
        std::ifstream a(one, std::ios::binary), b(two, std::ios::binary);
        std::stringstream sa, sb;
        sa << a.rdbuf();
        sb << b.rdbuf();
        EXPECT_EQ(sa.str(), sb.str()) << kind;
        EXPECT_GT(sa.str().size(), 100u) << kind;
    }
}

TEST_F(Edstat, MsdIsBallisticThenDiffusive) {
    const fs::path table = dir_ / "msd.tsv";
    ASSERT_EQ(run(edstat("msd " + (dir_ / "a.h5").string() + " -o " + table.string())), 0);
    const Rows t = read_table(table);
    ASSERT_GT(t.rows.size(), 40u);
    // Free flight at the shortest lag (0.025 τ, a quarter of the mean free time): slope near 2.
    EXPECT_GT(t.at(0, "slope_x"), 1.8);
    // Diffusive after many collisions: the mean local slope over t in [3, 6] τ (30–60 mean free
    // times, MSD ~ 5 d²) is 1 within 0.1 in every direction.
    for (const char* c : {"slope_x", "slope_y", "slope_z"}) {
        double sum = 0.0;
        int count = 0;
        for (std::size_t r = 0; r < t.rows.size(); ++r)
            if (t.at(r, "t") >= 3.0 && t.at(r, "t") <= 6.0) {
                sum += t.at(r, c);
                ++count;
            }
        ASSERT_GT(count, 3);
        EXPECT_NEAR(sum / count, 1.0, 0.1) << c;
    }
}

TEST_F(Edstat, SummaryTellsFluidFromCrystalAndMatchesCarnahanStarling) {
    const fs::path table = dir_ / "summary.tsv";
    ASSERT_EQ(run(edstat("summary " + (dir_ / "fluid.h5").string() + " " + (dir_ / "crystal.h5").string() + " -o " +
                         table.string())),
              0);
    std::ifstream in(table);
    std::string line, header, names;
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
        if (line.rfind("# columns:", 0) == 0) header = line;
        if (line.empty() || line[0] == '#') continue;
        if (names.empty()) {  // the header row of column names
            names = line;
            continue;
        }
        std::istringstream cells(line);
        std::vector<std::string> row;
        std::string cell;
        while (std::getline(cells, cell, '\t')) row.push_back(cell);
        rows.push_back(row);
    }
    // The columns in DESIGN.md's order.
    EXPECT_NE(header.find("run phi[1] restitution[1] shear_rate[1/tau] N[1] seed[1] T[m d^2/tau^2] T_over_shear2"),
              std::string::npos) << header;
    EXPECT_EQ(names.rfind("run\tphi\trestitution\tshear_rate\tN\tseed\tT\tT_over_shear2\t", 0), 0u) << names;
    ASSERT_EQ(rows.size(), 2u);
    auto value = [&](int row, int column) { return std::stod(rows[row].at(column)); };
    // Columns: 0 run, 6 T, 8 Z, 9 Z_CS, 18 Q6, 19 crystallised, 20 overlaps.
    EXPECT_EQ(rows[0][0], "fluid");
    EXPECT_NEAR(value(0, 6), 1.0, 1e-9);                       // elastic: T stays at T0
    EXPECT_NEAR(value(0, 8) / value(0, 9), 1.0, 0.02);         // 2.5×10⁵ collisions: Z to ~0.5 %
    EXPECT_LT(value(0, 18), 0.05);                             // melted: no bond order (N = 500)
    EXPECT_EQ(value(0, 19), 0.0);
    EXPECT_GT(value(1, 18), 0.3);                              // the FCC start kept its lattice
    EXPECT_EQ(value(1, 19), 1.0);
    EXPECT_EQ(value(0, 20), 0.0);
}

TEST_F(Edstat, FitsTheVacfAndRefusesUnknownColumnsAndEmptyWindows) {
    const fs::path vacf = dir_ / "fit_input.tsv", fit = dir_ / "fit.tsv";
    ASSERT_EQ(run(edstat("vacf " + (dir_ / "a.h5").string() + " -o " + vacf.string())), 0);
    ASSERT_EQ(run(edstat("fit " + vacf.string() + " --column psi --model exp --auto -o " + fit.string())), 0);
    const Rows t = read_table(fit);
    ASSERT_EQ(t.rows.size(), 1u);
    // ψ of a dilute-ish elastic fluid starts near exp(−t/τ) with τ of the order of the mean free time (~0.1).
    EXPECT_GT(t.at(0, "tau"), 0.03);
    EXPECT_LT(t.at(0, "tau"), 0.5);
    std::string err;
    EXPECT_EQ(run(edstat("fit " + vacf.string() + " --column psi_zx -o " + (dir_ / "x.tsv").string()), &err), 2);
    EXPECT_NE(err.find("psi_zx"), std::string::npos) << err;
    EXPECT_EQ(run(edstat("fit " + vacf.string() + " --column psi --window 1000:2000 -o " + (dir_ / "x.tsv").string()), &err), 2);
    EXPECT_NE(err.find("window"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir_ / "x.tsv"));
}

TEST_F(Edstat, Q6TableHasBothPlanesWithTheirNoiseFloorAndAGr) {
    const fs::path table = dir_ / "q6.tsv", gr = dir_ / "gr.tsv";
    ASSERT_EQ(run(edstat("q6 " + (dir_ / "fluid.h5").string() + " -o " + table.string() + " --gr " + gr.string())), 0);
    const Rows t = read_table(table);
    ASSERT_EQ(t.rows.size(), 2u);
    for (std::size_t r = 0; r < 2; ++r) {
        EXPECT_GT(t.at(r, "bonds_per_slab"), 20.0);
        EXPECT_NEAR(t.at(r, "noise_floor"), 1.0 / std::sqrt(t.at(r, "bonds_per_slab")), 1e-12);
        EXPECT_LT(t.at(r, "q6"), 3.0 * t.at(r, "noise_floor"));  // a fluid: no planar order above noise
    }
    // g(r) of hard spheres: empty well inside a diameter (slabs are 1 d thick, so some pairs sit
    // closer in projection), a contact peak above 1.
    const Rows g = read_table(gr);
    double peak = 0.0;
    for (std::size_t r = 0; r < g.rows.size(); ++r)
        if (g.at(r, "r") > 0.9 && g.at(r, "r") < 1.2) peak = std::max(peak, g.at(r, "g_xz"));
    EXPECT_GT(peak, 1.2);
    EXPECT_EQ(g.at(0, "g_xz"), 0.0);
}

TEST_F(Edstat, BadInputExitsTwoNamingItAndWritesNoTable) {
    const fs::path table = dir_ / "bad.tsv";
    std::ofstream(dir_ / "text.h5") << "not hdf5\n";
    struct Case {
        std::string arguments, must_name;
    };
    const std::vector<Case> cases = {
        {"vacf " + (dir_ / "missing.h5").string(), "missing.h5"},
        {"vacf " + (dir_ / "text.h5").string(), "text.h5"},
        {"vacf " + (dir_ / "quiet.h5").string(), "/results/vacf"},
        {"msd " + (dir_ / "quiet.h5").string(), "/results/msd"},
        {"vacf " + (dir_ / "a.h5").string() + " " + (dir_ / "quiet.h5").string(), "quiet.h5"},
    };
    for (const auto& c : cases) {
        std::string err;
        EXPECT_EQ(run(edstat(c.arguments + " -o " + table.string()), &err), 2) << c.arguments;
        EXPECT_NE(err.find(c.must_name), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(table)) << c.arguments;
        EXPECT_FALSE(fs::exists(table.string() + ".partial"));
    }
}
