// `edstat` as a user runs it: tables from real run files, and bad input refused with exit 2.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <gsl/gsl_cdf.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <tuple>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "command.hpp"
#include "crystallisation.hpp"
#include "damage_hdf5.hpp"
#include "h5file.hpp"
#include "output_file.hpp"
#include "sha256.hpp"
#include "solid_order.hpp"
#include "table_reader.hpp"

namespace fs = std::filesystem;

namespace {

fs::path suite_dir;  // the suite's own temporary directory (mkdtemp), where stderr is captured too

int run_status(const std::string& command, std::string* err = nullptr) { return test::run_status(command, suite_dir, err); }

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
        std::string pattern = (fs::temp_directory_path() / "edstat_tests_XXXXXX").string();
        ASSERT_NE(mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
        suite_dir = dir_;
        // Two seeds of one elastic state point at rest, and one run without correlators.
        // For the summary: a melted fluid of 500 and a superheated FCC crystal of 500.
        for (const auto& [name, seed, correlator] : {std::tuple{"a", 1, "multitau"}, std::tuple{"b", 2, "multitau"},
                                                      std::tuple{"quiet", 3, "off"}, std::tuple{"fluid", 4, "off"},
                                                      std::tuple{"crystal", 5, "off"}, std::tuple{"tc", 6, "multitau"},
                                                      std::tuple{"hot", 7, "multitau"}}) {
            const std::string n = std::string(name) == "fluid" || std::string(name) == "crystal" ? "500" : "108";
            const std::string phi = std::string(name) == "crystal" ? "0.55" : "0.3";
            const std::string length = std::string(name) == "fluid" || std::string(name) == "crystal"
                                           ? "equilibration = 300\nproduction = 500\n"
                                       : std::string(name) == "tc" || std::string(name) == "hot"
                                           ? "equilibration = 100\nproduction = 300\n"
                                           : "equilibration = 100\nproduction = 3000\n";
            // Two more runs of a's N and phi that differ in one state key each: tc_time and T0.
            const std::string system_extra = std::string(name) == "hot" ? "temperature = 2.0\n" : "";
            const std::string dynamics = std::string(name) == "tc" ? "[dynamics]\ntc_time = 0.001\n" : "";
            std::ofstream(dir_ / (std::string(name) + ".toml"))
                << "[system]\nparticles = " << n << "\npacking_fraction = " << phi << "\n" << system_extra << dynamics
                << "[run]\n" << length
                << "blocks = 20\nseed = " << seed << "\n[sample]\ninterval = 0.025\ncorrelator = \"" << correlator << "\"\n";
            const std::string command = std::string(EDSIM_BINARY) + " run " + (dir_ / (std::string(name) + ".toml")).string() +
                                        " -o " + (dir_ / (std::string(name) + ".h5")).string();
            ASSERT_EQ(run_status(command), 0) << command;
        }
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};

fs::path Edstat::dir_;

// EDSTAT_UNDER_TEST (optional) names another edstat binary to hold to the same contract, e.g. an
// older build, to see which of these tests it fails.
std::string edstat_binary() {
    const char* other = std::getenv("EDSTAT_UNDER_TEST");
    return other && *other ? other : EDSTAT_BINARY;
}

// Every call is bounded: an edstat that blocks on a FIFO or loops must fail the test, not hang it.
std::string edstat(const std::string& arguments) { return "timeout 20 " + edstat_binary() + " " + arguments; }

// (Appended piece by piece: GCC 12 warns wrongly about "'" + string + "'" once inlined, bug 105651.)
std::string quoted(const fs::path& path) {
    std::string out = "'";
    out += path.string();
    out += '\'';
    return out;
}

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The names in `dir` that end in ".partial" or ".lock": what a failed or refused write must not leave.
std::vector<std::string> leftovers(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.ends_with(".partial") || name.ends_with(".lock")) names.push_back(name);
    }
    return names;
}

// A copy of `from` at `to`, changed in place with the HDF5 C API by `change`(file).
template <typename Change>
void damaged_copy(const fs::path& from, const fs::path& to, Change change) {
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    const hid_t file = H5Fopen(to.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0) << to;
    change(file);
    H5Fclose(file);
}

using test::replace_with_empty;

}  // namespace

// The vacf sums of a run file, read here with HDF5 directly: origins [B][L], sum [B][L][3][3].
struct VacfBlocks {
    std::vector<double> lag, sum, origins;
    std::size_t blocks = 0, lags = 0;
    double component(std::size_t block, std::size_t lag, int c) const {
        return sum[(block * lags + lag) * 9 + c] / origins[block * lags + lag];
    }
};

VacfBlocks read_vacf_blocks(const fs::path& path) {
    const common::h5::Handle f = common::h5::open_file(path.string());
    VacfBlocks out;
    std::vector<hsize_t> dims;
    out.lag = common::h5::read_doubles(f, "/results/vacf/lag");
    out.sum = common::h5::read_doubles(f, "/results/vacf/sum", &dims);
    for (const auto o : common::h5::read_int64s(f, "/results/vacf/origins")) out.origins.push_back(static_cast<double>(o));
    out.blocks = dims.at(0);
    out.lags = dims.at(1);
    return out;
}

TEST_F(Edstat, VacfStartsAtTheTemperatureAndIsIsotropicAtRest) {
    const fs::path table = dir_ / "vacf.tsv";
    ASSERT_EQ(run_status(edstat("vacf " + (dir_ / "a.h5").string() + " " + (dir_ / "b.h5").string() + " -o " + table.string())), 0);
    const Rows t = read_table(table);
    ASSERT_GT(t.rows.size(), 40u);
    EXPECT_EQ(t.at(0, "t"), 0.0);
    // ψ(0) = 1 holds by construction; what can be wrong is the correlation it divides by. At lag 0
    // corr = ⟨|Δu|²⟩/3 per sphere = Σ|v|²/(3N) = T (N − 1)/N at every sample, and an elastic run at
    // rest keeps T = T0 = 1 exactly (velocities rescaled to it, energy conserved to ~1e-13).
    EXPECT_NEAR(t.at(0, "corr"), 107.0 / 108.0, 1e-9);
    // The scaled time of an elastic run is t / t_E with Enskog's mean free time at T = 1,
    // t_E = 1/(4ρ g(1) √π), ρ = 6φ/π and the Carnahan–Starling contact value at φ = 0.3.
    const double phi = 0.3, rho = 6.0 * phi / std::numbers::pi, g1 = (1 - phi / 2) / std::pow(1 - phi, 3);
    const double t_enskog = 1.0 / (4.0 * rho * g1 * std::sqrt(std::numbers::pi));
    for (std::size_t r = 0; r < t.rows.size(); r += 10)
        EXPECT_NEAR(t.at(r, "t_over_tE"), t.at(r, "t") / t_enskog, 1e-12 * (1.0 + t.at(r, "t") / t_enskog));
    // At rest the three directions are equivalent: ψ_xx − ψ_yy (and the other pairs) vanishes at
    // every lag up to 2τ within 4.5 errors. The errors are not the jackknife's under test: they
    // come from the 40 production blocks of the two runs read here from the run files, as the
    // plain standard error of the per-block differences (each block's ψ from its own sums). Their
    // ratio over the error follows Student's t with 39 degrees of freedom: 4.5 errors is a
    // two-sided 6e-5 test, so a false alarm among the ~150 comparisons has odds of about 1 %.
    const VacfBlocks a = read_vacf_blocks(dir_ / "a.h5"), b = read_vacf_blocks(dir_ / "b.h5");
    ASSERT_EQ(a.lag, b.lag);
    int compared = 0;
    for (std::size_t r = 1; r < t.rows.size() && t.at(r, "t") <= 2.0; ++r) {
        const auto lag = static_cast<std::size_t>(std::find(a.lag.begin(), a.lag.end(), t.at(r, "t")) - a.lag.begin());
        ASSERT_LT(lag, a.lags) << "the table's lag " << t.at(r, "t") << " is not in the run file";
        for (const auto& [x, y, cx, cy] : {std::tuple{"psi_xx", "psi_yy", 0, 4}, std::tuple{"psi_yy", "psi_zz", 4, 8},
                                            std::tuple{"psi_xx", "psi_zz", 0, 8}}) {
            std::vector<double> differences;
            for (const VacfBlocks* run : {&a, &b})
                for (std::size_t k = 0; k < run->blocks; ++k)
                    differences.push_back(run->component(k, lag, cx) / run->component(k, 0, cx) -
                                          run->component(k, lag, cy) / run->component(k, 0, cy));
            const double n = static_cast<double>(differences.size());
            double mean = 0.0, var = 0.0;
            for (const double d : differences) mean += d / n;
            for (const double d : differences) var += (d - mean) * (d - mean) / (n - 1.0);
            const double error = std::sqrt(var / n);
            EXPECT_LT(std::fabs(t.at(r, x) - t.at(r, y)), 4.5 * error) << x << " vs " << y << " at t = " << t.at(r, "t");
            // and the jackknife's error of ψ_xx is of the size the blocks say (within a factor 2:
            // a √2 from combining two components, and the scatter of 40 blocks' variance, ±25 %).
            if (std::string(x) == "psi_xx" && std::string(y) == "psi_yy") {
                EXPECT_GT(t.at(r, "psi_xx_err"), 0.25 * error) << "t = " << t.at(r, "t");
                EXPECT_LT(t.at(r, "psi_xx_err"), 2.0 * error) << "t = " << t.at(r, "t");
            }
            ++compared;
        }
    }
    EXPECT_GT(compared, 60);
}

TEST_F(Edstat, IdenticalInputGivesIdenticalBytes) {
    for (const char* kind : {"vacf", "msd", "summary", "q6"}) {
        const fs::path one = dir_ / (std::string(kind) + "_1.tsv"), two = dir_ / (std::string(kind) + "_2.tsv");
        const std::string inputs = (dir_ / "a.h5").string() + " ";
        ASSERT_EQ(run_status(edstat(std::string(kind) + " " + inputs + "-o " + one.string())), 0);
        fs::copy_file(one, two, fs::copy_options::overwrite_existing);
        ASSERT_EQ(run_status(edstat(std::string(kind) + " " + inputs + "-o " + one.string())), 0);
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
    ASSERT_EQ(run_status(edstat("msd " + (dir_ / "a.h5").string() + " -o " + table.string())), 0);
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
    ASSERT_EQ(run_status(edstat("summary " + (dir_ / "fluid.h5").string() + " " + (dir_ / "crystal.h5").string() + " -o " +
                         table.string())),
              0);
    std::ifstream in(table);
    std::string line, header, names, first_label;
    while (std::getline(in, line)) {
        if (line.rfind("# columns:", 0) == 0) header = line;
        if (line.empty() || line[0] == '#') continue;
        if (names.empty()) {  // the header row of column names
            names = line;
            continue;
        }
        if (first_label.empty()) first_label = line.substr(0, line.find('\t'));
    }
    // The columns in the order docs/design.md gives.
    EXPECT_NE(header.find("run phi[1] restitution[1] shear_rate[1/tau] N[1] seed[1] T[m d^2/tau^2] T_over_shear2"),
              std::string::npos) << header;
    EXPECT_EQ(names.rfind("run\tphi\trestitution\tshear_rate\tN\tseed\tT\tT_over_shear2\t", 0), 0u) << names;
    // Values by column name, with the analysis' reader.
    const Rows t = read_table(table);
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(first_label, "fluid");
    EXPECT_NEAR(t.at(0, "T"), 1.0, 1e-9);  // elastic: T stays at T0 (energy conserved to ~1e-13)
    // Z of 2.5×10⁵ collisions has a block error of ~0.1 %, CS is 0.1 % low at φ = 0.3 and the
    // finite size of N = 500 shifts Z by O(1/N): 2 % is far outside all three and catches a
    // pressure tensor off by a factor (a virial with its ½ missing is 60 % off).
    EXPECT_NEAR(t.at(0, "Z") / t.at(0, "Z_CS"), 1.0, 0.02);
    // At rest the shear stress averages to zero: P_xy within 4 of its batch-means errors of 0, and
    // that error a fraction of the pressure's scale (P ~ 1 here) but not zero.
    EXPECT_GT(t.at(0, "Pxy_err"), 0.0);
    EXPECT_LT(t.at(0, "Pxy_err"), 0.1);
    EXPECT_LT(std::fabs(t.at(0, "Pxy")), 4.0 * t.at(0, "Pxy_err")) << t.at(0, "Pxy") << " +- " << t.at(0, "Pxy_err");
    EXPECT_LT(t.at(0, "Q6"), 0.05);   // melted: no bond order (N = 500: ~1/√(6N) ≈ 0.02)
    EXPECT_EQ(t.at(0, "crystallised"), 0.0);
    EXPECT_GT(t.at(1, "Q6"), 0.3);    // the FCC start kept its lattice (perfect FCC: 0.575)
    EXPECT_EQ(t.at(1, "crystallised"), 1.0);
    EXPECT_EQ(t.at(0, "overlaps"), 0.0);
}

// The parameters table restates each run's stored config (text and numbers) and its box, and gives
// the hard-sphere values of its state point from the same formulas as the engine (common/).
TEST_F(Edstat, ParametersRestateTheStoredConfigAndTheBoxOfEachRun) {
    const fs::path table = dir_ / "parameters.tsv";
    ASSERT_EQ(run_status(edstat("summary --parameters " + quoted(dir_ / "a.h5") + " " + quoted(dir_ / "quiet.h5") + " " +
                                quoted(dir_ / "hot.h5") + " -o " + quoted(table))),
              0);
    std::ifstream in(table);
    std::string line;
    std::vector<std::string> names;
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> fields;
        std::stringstream split(line);
        for (std::string field; std::getline(split, field, '\t');) fields.push_back(field);
        if (names.empty()) names = fields;
        else rows.push_back(fields);
    }
    ASSERT_EQ(rows.size(), 3u);
    auto at = [&](std::size_t row, const std::string& column) {
        const auto k = std::find(names.begin(), names.end(), column);
        if (k == names.end()) throw std::runtime_error("no column " + column);
        return rows.at(row).at(static_cast<std::size_t>(k - names.begin()));
    };
    auto number = [&](std::size_t row, const std::string& column) { return std::stod(at(row, column)); };
    EXPECT_EQ(at(0, "run"), "a");
    EXPECT_EQ(at(0, "start"), "fcc");
    EXPECT_EQ(at(0, "correlator"), "multitau");
    EXPECT_EQ(at(1, "correlator"), "off");
    EXPECT_EQ(number(0, "N"), 108.0);
    EXPECT_EQ(number(0, "phi"), 0.3);
    EXPECT_EQ(number(0, "seed"), 1.0);
    EXPECT_EQ(number(0, "production"), 3000.0);
    EXPECT_EQ(number(0, "equilibration"), 100.0);
    EXPECT_EQ(number(0, "blocks"), 20.0);
    EXPECT_EQ(number(0, "interval"), 0.025);
    EXPECT_EQ(number(2, "T0"), 2.0);
    // The box edge is the run file's own, which holds N spheres at phi.
    const double box = number(0, "box_length");
    EXPECT_NEAR(108.0 * std::numbers::pi / (6.0 * box * box * box), 0.3, 1e-14);
    EXPECT_NEAR(number(0, "number_density"), 6.0 * 0.3 / std::numbers::pi, 1e-15);
    // Carnahan-Starling at phi = 0.3: Z = 1.657 / 0.343 = 4.8309..., g(1) = 0.85 / 0.343.
    EXPECT_NEAR(number(0, "Z_CS"), (1 + 0.3 + 0.09 - 0.027) / 0.343, 1e-12);
    EXPECT_NEAR(number(0, "g_CS"), 0.85 / 0.343, 1e-12);
    // Enskog's mean free time at T0 scales as 1/sqrt(T0); the T = 1 columns do not depend on T0.
    EXPECT_NEAR(number(0, "mean_free_time_enskog_T0") / number(2, "mean_free_time_enskog_T0"), std::sqrt(2.0), 1e-12);
    EXPECT_EQ(at(0, "sound_speed_T1"), at(2, "sound_speed_T1"));
    EXPECT_EQ(at(0, "nu_enskog_T1"), at(2, "nu_enskog_T1"));
}

TEST_F(Edstat, FitsTheVacfAndRefusesUnknownColumnsAndEmptyWindows) {
    const fs::path vacf = dir_ / "fit_input.tsv", fit = dir_ / "fit.tsv";
    ASSERT_EQ(run_status(edstat("vacf " + (dir_ / "a.h5").string() + " -o " + vacf.string())), 0);
    ASSERT_EQ(run_status(edstat("fit " + vacf.string() + " --column psi --model exp --auto -o " + fit.string())), 0);
    const Rows t = read_table(fit);
    ASSERT_EQ(t.rows.size(), 1u);
    // ψ of a dilute-ish elastic fluid starts near exp(−t/τ) with τ of the order of the mean free time (~0.1).
    EXPECT_GT(t.at(0, "tau"), 0.03);
    EXPECT_LT(t.at(0, "tau"), 0.5);
    // Its errors come from the data: the fit repeated on the vacf table's jackknife replicates, one
    // per block, with the Student-t interval on (blocks − 1) degrees of freedom around it.
    const double replicates = t.at(0, "replicates");
    ASSERT_GE(replicates, 2.0);
    const double half = gsl_cdf_tdist_Pinv(0.975, replicates - 1.0) * t.at(0, "tau_err");
    EXPECT_NEAR(t.at(0, "tau_lo"), t.at(0, "tau") - half, 1e-9 * t.at(0, "tau"));
    EXPECT_NEAR(t.at(0, "tau_hi"), t.at(0, "tau") + half, 1e-9 * t.at(0, "tau"));
    EXPECT_GT(t.at(0, "tau_model_err"), 0.0);
    EXPECT_GE(t.at(0, "tau_syst"), 0.0);
    std::string err;
    EXPECT_EQ(run_status(edstat("fit " + vacf.string() + " --column psi_zx -o " + (dir_ / "x.tsv").string()), &err), 2);
    EXPECT_NE(err.find("psi_zx"), std::string::npos) << err;
    EXPECT_EQ(run_status(edstat("fit " + vacf.string() + " --column psi --window 1000:2000 -o " + (dir_ / "x.tsv").string()), &err), 2);
    EXPECT_NE(err.find("window"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir_ / "x.tsv"));
}

TEST_F(Edstat, Q6TableHasBothPlanesWithTheirMeasuredFloorAndAGr) {
    const fs::path table = dir_ / "q6.tsv", gr = dir_ / "gr.tsv";
    ASSERT_EQ(run_status(edstat("q6 " + (dir_ / "fluid.h5").string() + " -o " + table.string() + " --gr " + gr.string())), 0);
    const Rows t = read_table(table);
    ASSERT_EQ(t.rows.size(), 2u);
    // The slabs recounted here from the stored frames (all of them, as the table takes): slabs
    // 1 d thick at y (plane x–z) or z (plane x–y) = (s + ½) L / ⌊L⌋. Their bonds are the edges of
    // a periodic triangulation, exactly three per member (Euler on the torus), so the table's
    // mean bonds per slab is three times the mean membership.
    {
        const common::h5::Handle f = common::h5::open_file((dir_ / "fluid.h5").string());
        std::vector<hsize_t> dims;
        const auto position = common::h5::read_doubles(f, "/particles/all/position/value", &dims);
        const auto edges = common::h5::read_doubles(f, "/particles/all/box/edges/value");
        const std::size_t frames = dims.at(0), n = dims.at(1);
        const double L = edges[0];
        const int slabs = static_cast<int>(std::floor(L));
        for (std::size_t plane = 0; plane < 2; ++plane) {
            const int normal = plane == 0 ? 1 : 2;  // row 0 is x–z, row 1 x–y
            double members = 0.0, samples = 0.0;
            for (std::size_t fr = 0; fr < frames; ++fr)
                for (int s = 0; s < slabs; ++s) {
                    const double centre = (s + 0.5) * L / slabs;
                    double count = 0.0;
                    for (std::size_t i = 0; i < n; ++i) {
                        double d = position[3 * (fr * n + i) + normal] - centre;
                        d -= L * std::round(d / L);
                        if (std::fabs(d) < 0.5) count += 1.0;
                    }
                    if (count < 3) continue;
                    members += count;
                    samples += 1.0;
                }
            EXPECT_NEAR(t.at(plane, "bonds_per_slab"), 3.0 * members / samples, 1e-9) << "plane " << plane;
            EXPECT_EQ(t.at(plane, "samples"), samples) << "plane " << plane;
        }
    }
    for (std::size_t r = 0; r < 2; ++r) {
        EXPECT_GT(t.at(r, "bonds_per_slab"), 20.0);
        // A fluid has no planar order. q6 = |Σ|/B sits on its noise floor, the q6 of the same
        // slabs' points placed at random (30 % allowance for the packed neighbours' angular
        // correlations, and 4 errors); the unbiased ψ6² is small against 1 and within 4 errors
        // plus 0.02 of the random points' (whose bonds are uncorrelated: ~0).
        EXPECT_LT(std::fabs(t.at(r, "q6") - t.at(r, "q6_random")), 0.3 * t.at(r, "q6_random") + 4.0 * t.at(r, "q6_err"))
            << "q6 " << t.at(r, "q6") << " ± " << t.at(r, "q6_err") << ", random points " << t.at(r, "q6_random");
        EXPECT_LT(std::fabs(t.at(r, "psi6_squared") - t.at(r, "psi6_squared_random")),
                  0.02 + 4.0 * std::hypot(t.at(r, "psi6_squared_err"), t.at(r, "psi6_squared_random_err")))
            << "psi6^2 " << t.at(r, "psi6_squared") << ", random points " << t.at(r, "psi6_squared_random");
        EXPECT_LT(std::fabs(t.at(r, "psi6_squared_random")), 4.0 * t.at(r, "psi6_squared_random_err") + 1e-3);
        // No layering in a fluid at rest: the most significant bin of ρ(y) is a fluctuation.
        EXPECT_LT(t.at(r, "layering_sigmas"), 5.0);
        std::printf("plane %zu: q6 %.4f +- %.4f (random points %.4f), psi6^2 %.4f +- %.4f (random %.4f), layering %.2f sigma\n",
                    r, t.at(r, "q6"), t.at(r, "q6_err"), t.at(r, "q6_random"), t.at(r, "psi6_squared"),
                    t.at(r, "psi6_squared_err"), t.at(r, "psi6_squared_random"), t.at(r, "layering_sigmas"));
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
        EXPECT_EQ(run_status(edstat(c.arguments + " -o " + table.string()), &err), 2) << c.arguments;
        EXPECT_NE(err.find(c.must_name), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(table)) << c.arguments;
        EXPECT_FALSE(fs::exists(table.string() + ".partial"));
    }
}

// ---- Outputs that must never be written: an input, a device or FIFO, a link, a directory ----

TEST_F(Edstat, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
    const fs::path run = dir_ / "a.h5", alias = dir_ / "a_alias.h5";
    fs::remove(alias);
    fs::create_hard_link(run, alias);
    const std::string before = common::sha256_hex(file_bytes(run));
    struct Case {
        std::string arguments, must_name;
    };
    const std::vector<Case> cases = {
        {"vacf " + quoted(run) + " -o " + quoted(run), "a.h5"},
        {"msd " + quoted(run) + " -o " + quoted(alias), "a_alias.h5"},
        {"summary " + quoted(run) + " -o " + quoted(run), "a.h5"},
        {"q6 " + quoted(run) + " -o " + quoted(dir_ / "q6_in.tsv") + " --gr " + quoted(run), "a.h5"},
    };
    for (const auto& c : cases) {
        std::string err;
        EXPECT_EQ(run_status(edstat(c.arguments), &err), 2) << c.arguments;
        EXPECT_NE(err.find(c.must_name), std::string::npos) << err;
        EXPECT_EQ(common::sha256_hex(file_bytes(run)), before) << "the run file was changed by: " << c.arguments;
    }
    EXPECT_FALSE(fs::exists(dir_ / "q6_in.tsv"));
    EXPECT_TRUE(leftovers(dir_).empty());
    fs::remove(alias);
}

TEST_F(Edstat, AFifoOrASymlinkAsOutputIsRefusedAndLeftAsItWas) {
    const fs::path fifo = dir_ / "out.fifo", target = dir_ / "target.tsv", link = dir_ / "link.tsv";
    fs::remove(fifo);
    fs::remove(link);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
    std::ofstream(target) << "keep me\n";
    fs::create_symlink(target, link);
    for (const std::string kind : {"vacf", "msd", "summary", "q6"}) {
        std::string err;
        EXPECT_EQ(run_status(edstat(kind + " " + quoted(dir_ / "a.h5") + " -o " + quoted(fifo)), &err), 2) << kind;
        EXPECT_NE(err.find("out.fifo"), std::string::npos) << err;
        EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo))) << kind << ": the FIFO was replaced";
        EXPECT_EQ(run_status(edstat(kind + " " + quoted(dir_ / "a.h5") + " -o " + quoted(link)), &err), 2) << kind;
        EXPECT_NE(err.find("link.tsv"), std::string::npos) << err;
        EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link))) << kind << ": the link was replaced";
        EXPECT_EQ(file_bytes(target), "keep me\n");
    }
    EXPECT_TRUE(leftovers(dir_).empty());
    fs::remove(fifo);
    fs::remove(link);
    fs::remove(target);
}

TEST_F(Edstat, UnusableOutputPathsExitTwoBeforeAnyWorkAndLeaveNothing) {
    const fs::path work = dir_ / "paths";
    fs::create_directories(work / "sub");
    const std::string in = " " + quoted(dir_ / "a.h5");
    for (const std::string output : {"sub", "''", "x/", "sub/", "missing/x.tsv"}) {
        for (const std::string kind : {"vacf", "msd"}) {
            std::string err;
            const std::string command = "cd " + quoted(work) + " && " + edstat(kind + in + " -o " + output);
            EXPECT_EQ(run_status(command, &err), 2) << command;
            EXPECT_NE(err.find("output"), std::string::npos) << err;
        }
        std::string err;
        EXPECT_EQ(run_status("cd " + quoted(work) + " && " + edstat("q6" + in + " -o ok.tsv --gr " + output), &err), 2)
            << output;
        EXPECT_FALSE(fs::exists(work / "ok.tsv")) << "q6 wrote its table before refusing --gr " << output;
    }
    std::vector<std::string> left = leftovers(work);
    for (const std::string& name : leftovers(work / "sub")) left.push_back("sub/" + name);
    EXPECT_TRUE(left.empty()) << left.front();
    EXPECT_TRUE(fs::is_directory(work / "sub"));
    fs::remove_all(work);
}

TEST_F(Edstat, DashWritesTheTableToStandardOutput) {
    const fs::path work = dir_ / "stdout", captured = dir_ / "stdout.txt";
    fs::create_directories(work);
    ASSERT_EQ(run_status("cd " + quoted(work) + " && " + edstat("vacf " + quoted(dir_ / "a.h5") + " -o - > " +
                                                                quoted(captured))),
              0);
    const std::string text = file_bytes(captured);
    EXPECT_NE(text.find("\nt\tt_over_tE\tpsi\tpsi_err\t"), std::string::npos) << text.substr(0, 400);
    EXPECT_TRUE(fs::is_empty(work)) << "'-o -' made a file";
    ASSERT_EQ(run_status("cd " + quoted(work) + " && " + edstat("q6 " + quoted(dir_ / "a.h5") + " -o q6.tsv --gr - > " +
                                                                quoted(captured))),
              0);
    EXPECT_NE(file_bytes(captured).find("\nr\tg_xz\tg_xy\n"), std::string::npos);
    EXPECT_TRUE(fs::exists(work / "q6.tsv"));
    fs::remove_all(work);
    fs::remove(captured);
}

TEST_F(Edstat, ASecondWriterOfTheSameOutputExitsFiveNamingIt) {
    const fs::path output = dir_ / "busy.tsv";
    std::string err;
    {
        const common::OutputLock held(output.string());  // this test process is the first writer
        EXPECT_EQ(run_status(edstat("vacf " + quoted(dir_ / "a.h5") + " -o " + quoted(output)), &err), 5);
        EXPECT_NE(err.find("busy.tsv"), std::string::npos) << err;
        EXPECT_NE(err.find(std::to_string(getpid())), std::string::npos) << "the holder is named: " << err;
        EXPECT_FALSE(fs::exists(output));
        EXPECT_FALSE(fs::exists(output.string() + ".partial"));
    }
    EXPECT_EQ(run_status(edstat("vacf " + quoted(dir_ / "a.h5") + " -o " + quoted(output))), 0);
    EXPECT_TRUE(leftovers(dir_).empty());
    fs::remove(output);
}

// ---- Damaged or wrong inputs: exit 2, a message naming the file and the problem, nothing written ----

struct BadInput {
    std::string arguments, must_name, problem;
};

void expect_refused(const std::vector<BadInput>& cases, const fs::path& dir) {
    const fs::path table = dir / "refused.tsv";
    for (const auto& c : cases) {
        std::string err;
        EXPECT_EQ(run_status(edstat(c.arguments + " -o " + quoted(table)), &err), 2) << c.arguments << "\n" << err;
        EXPECT_NE(err.find(c.must_name), std::string::npos) << c.arguments << ": " << err;
        EXPECT_NE(err.find(c.problem), std::string::npos) << c.arguments << ": " << err;
        EXPECT_EQ(err.find("_M_range_check"), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(table)) << c.arguments;
        EXPECT_TRUE(leftovers(dir).empty()) << c.arguments;
    }
}

TEST_F(Edstat, RunFilesWithoutFramesOrWithEmptyDatasetsExitTwo) {
    const fs::path frameless = dir_ / "frameless.h5", empty_t = dir_ / "empty_temperature.h5",
                   empty_lag = dir_ / "empty_lag.h5", keyless = dir_ / "keyless.h5";
    damaged_copy(dir_ / "a.h5", frameless, [](hid_t f) {
        replace_with_empty(f, "/particles/all/position/value", {0, 108, 3});
        replace_with_empty(f, "/particles/all/velocity/value", {0, 108, 3});
        replace_with_empty(f, "/particles/all/box/edges/value", {0, 3, 3});
    });
    damaged_copy(dir_ / "a.h5", empty_t, [](hid_t f) { replace_with_empty(f, "/results/production/temperature", {0}); });
    damaged_copy(dir_ / "a.h5", empty_lag, [](hid_t f) {
        replace_with_empty(f, "/parameters/counters/max_overlap", {0});
    });
    // A config with no state keys at all, stored where edsim stores its canonical config.
    damaged_copy(dir_ / "a.h5", keyless, [](hid_t f) {
        ASSERT_GE(H5Ldelete(f, "/parameters/config", H5P_DEFAULT), 0);
        const common::h5::Handle parameters = common::h5::open_group(f, "/parameters");
        common::h5::write_string(parameters, "config", "[run]\nseed = 1\n");
    });
    std::vector<BadInput> cases;
    for (const std::string kind : {"vacf", "msd", "summary", "q6"}) {
        cases.push_back({kind + " " + quoted(frameless), "frameless.h5", "no snapshot frames"});
        cases.push_back({kind + " " + quoted(keyless), "keyless.h5", "particles"});
    }
    for (const std::string kind : {"vacf", "msd", "summary"}) {
        cases.push_back({kind + " " + quoted(empty_t), "empty_temperature.h5", "/results/production/temperature"});
        cases.push_back({kind + " " + quoted(empty_lag), "empty_lag.h5", "/parameters/counters/max_overlap"});
    }
    expect_refused(cases, dir_);
    for (const auto& path : {frameless, empty_t, empty_lag, keyless}) fs::remove(path);
}

// For the crystallisation watch, made only by the tests that read them (every test process of
// this suite makes its own runs): the FCC start at phi = 0.5 (a superheated crystal over this
// run), and the compressed (disordered) start at phi = 0.5 over 2000 collisions per sphere with a
// snapshot every tau (about 20 collisions per sphere).
fs::path watched_run(const fs::path& dir, const std::string& name) {
    const fs::path out = dir / (name + ".h5"), config = dir / (name + ".toml");
    if (fs::exists(out)) return out;
    std::ofstream(config) << (name == "fcc50"
                                  ? "[system]\nparticles = 500\npacking_fraction = 0.5\n[run]\nequilibration = 100\n"
                                    "production = 500\nblocks = 5\nseed = 8\n[sample]\ncorrelator = \"off\"\n"
                                  : "[system]\nparticles = 500\npacking_fraction = 0.5\nstart = \"compressed\"\n"
                                    "[run]\nequilibration = 0\nproduction = 2000\nblocks = 20\nseed = 9\n"
                                    "[sample]\nsnapshot_interval = 1.0\ncorrelator = \"off\"\n");
    const std::string command = std::string(EDSIM_BINARY) + " run " + config.string() + " -o " + out.string() + " --quiet";
    EXPECT_EQ(run_status(command), 0) << command;
    return out;
}

// The watch's records of a run file, read here with HDF5 directly.
std::vector<double> watch_values(const fs::path& path, const char* what = "value") {
    const common::h5::Handle f = common::h5::open_file(path.string());
    return common::h5::read_doubles(f, std::string("/results/solid_fraction/") + what);
}

TEST_F(Edstat, SummaryDatesCrystallisationFromTheWatch) {
    const fs::path table = dir_ / "summary_watch.tsv";
    const fs::path fcc50 = watched_run(dir_, "fcc50"), compressed50 = watched_run(dir_, "compressed50");
    ASSERT_EQ(run_status(edstat("summary " + quoted(fcc50) + " " + quoted(compressed50) + " " +
                                quoted(dir_ / "fluid.h5") + " " + quoted(dir_ / "crystal.h5") + " -o " + quoted(table))),
              0);
    const Rows t = read_table(table);
    ASSERT_EQ(t.rows.size(), 4u);
    const double threshold = analysis::crystallised_solid_fraction;
    // FCC at phi = 0.5: crystalline from the start (the perfect lattice reads 1; measured 0.6 .. 0.9
    // once it vibrates), so crystallised_at is the first record's time, 0.
    EXPECT_EQ(t.at(0, "crystallised_at"), 0.0);
    EXPECT_GT(t.at(0, "solid_fraction_max"), threshold);
    EXPECT_LE(t.at(0, "solid_fraction_max"), 1.0);
    EXPECT_EQ(watch_values(fcc50).front(), 1.0);
    // The compressed fluid at phi = 0.5 never passes the threshold over 2000 collisions per sphere
    // (measured at N = 500 over 2×10⁴ collisions per sphere, two seeds: at most 1 %, five spheres;
    // the threshold is 10 %).
    EXPECT_TRUE(std::isnan(t.at(1, "crystallised_at"))) << t.at(1, "crystallised_at");
    EXPECT_LT(t.at(1, "solid_fraction_max"), threshold);
    const std::vector<double> values = watch_values(compressed50), times = watch_values(compressed50, "time");
    EXPECT_GT(values.size(), 50u) << "a record per snapshot, about one per tau";
    EXPECT_EQ(times.front(), 0.0);
    for (std::size_t k = 0; k < values.size(); ++k) EXPECT_LT(values[k], threshold) << "record at t = " << times[k];
    EXPECT_EQ(t.at(1, "solid_fraction_max"), *std::max_element(values.begin(), values.end()));
    // FCC at phi = 0.3 melts in its equilibration: crystallised at 0 (the lattice start), but no
    // production record is solid; FCC at phi = 0.55 stays a crystal.
    EXPECT_EQ(t.at(2, "crystallised_at"), 0.0);
    EXPECT_LT(t.at(2, "solid_fraction_max"), threshold);
    EXPECT_EQ(t.at(3, "crystallised_at"), 0.0);
    EXPECT_GT(t.at(3, "solid_fraction_max"), 0.5);
    // The final-frame verdict stays beside the watch's.
    EXPECT_EQ(t.at(0, "crystallised"), 1.0);
    EXPECT_EQ(t.at(1, "crystallised"), 0.0);
}

TEST_F(Edstat, SummaryOfARunFileWithoutTheWatchUsesItsSnapshots) {
    // A run file of an engine before the watch: the solid fraction of each stored frame instead,
    // and a note that says so.
    const fs::path old = dir_ / "before_watch.h5", table = dir_ / "summary_old.tsv";
    damaged_copy(watched_run(dir_, "fcc50"), old, [](hid_t f) {
        ASSERT_GE(H5Ldelete(f, "/results/solid_fraction", H5P_DEFAULT), 0);
        ASSERT_GE(H5Ldelete(f, "/results/solid_fraction_block", H5P_DEFAULT), 0);
    });
    ASSERT_EQ(run_status(edstat("summary " + quoted(old) + " -o " + quoted(table))), 0);
    EXPECT_NE(file_bytes(table).find("before_watch.h5: no crystallisation watch"), std::string::npos) << file_bytes(table);
    const Rows t = read_table(table);
    const common::h5::Handle f = common::h5::open_file(old.string());
    std::vector<hsize_t> dims;
    const std::vector<double> positions = common::h5::read_doubles(f, "/particles/all/position/value", &dims);
    const std::vector<double> times = common::h5::read_doubles(f, "/particles/all/position/time");
    const std::vector<double> edges = common::h5::read_doubles(f, "/particles/all/box/edges/value");
    double most = 0.0, first = std::nan("");
    for (std::size_t frame = 0; frame < dims[0]; ++frame) {
        const std::span<const double> xyz(positions.data() + frame * dims[1] * 3, dims[1] * 3);
        const double value = common::solid_fraction(xyz, {edges[9 * frame], edges[9 * frame + 3]});
        most = std::max(most, value);
        if (std::isnan(first) && value > analysis::crystallised_solid_fraction) first = times[frame];
    }
    EXPECT_EQ(t.at(0, "solid_fraction_max"), most);
    EXPECT_EQ(t.at(0, "crystallised_at"), first);
    EXPECT_GT(first, 0.0) << "no record at t = 0 then: the first snapshot is at the start of production";
    EXPECT_EQ(t.at(0, "crystallised_at"), times.front());
}

TEST_F(Edstat, ADamagedWatchIsRefusedNamingIt) {
    const fs::path empty = dir_ / "empty_watch.h5", short_values = dir_ / "short_watch.h5";
    const fs::path fcc50 = watched_run(dir_, "fcc50");
    damaged_copy(fcc50, empty, [](hid_t f) {
        replace_with_empty(f, "/results/solid_fraction/time", {0});
        replace_with_empty(f, "/results/solid_fraction/value", {0});
    });
    damaged_copy(fcc50, short_values, [](hid_t f) { replace_with_empty(f, "/results/solid_fraction/value", {0}); });
    expect_refused({{"summary " + quoted(empty), "empty_watch.h5", "/results/solid_fraction/time holds no records"},
                    {"summary " + quoted(short_values), "short_watch.h5", "/results/solid_fraction/value does not match"}},
                   dir_);
    for (const auto& path : {empty, short_values}) fs::remove(path);
}

TEST_F(Edstat, RunsThatDifferInAnyStateKeyAreNotPooled) {
    std::vector<BadInput> cases;
    for (const std::string kind : {"vacf", "msd"}) {
        cases.push_back({kind + " " + quoted(dir_ / "a.h5") + " " + quoted(dir_ / "tc.h5"), "tc.h5", "tc_time"});
        cases.push_back({kind + " " + quoted(dir_ / "a.h5") + " " + quoted(dir_ / "hot.h5"), "hot.h5", "temperature"});
    }
    // q6 pools snapshots: of one N and one phi only.
    cases.push_back({"q6 " + quoted(dir_ / "a.h5") + " " + quoted(dir_ / "fluid.h5"), "fluid.h5", "particles"});
    cases.push_back({"q6 " + quoted(dir_ / "fluid.h5") + " " + quoted(dir_ / "crystal.h5"), "crystal.h5", "packing_fraction"});
    expect_refused(cases, dir_);
}

TEST_F(Edstat, TheSameRunGivenTwiceIsRefused) {
    const fs::path copy = dir_ / "a_copy.h5", link = dir_ / "a_link.h5";
    fs::copy_file(dir_ / "a.h5", copy, fs::copy_options::overwrite_existing);
    fs::remove(link);
    fs::create_hard_link(dir_ / "a.h5", link);
    std::vector<BadInput> cases;
    for (const std::string kind : {"vacf", "msd", "summary", "q6"}) {
        cases.push_back({kind + " " + quoted(dir_ / "a.h5") + " " + quoted(dir_ / "a.h5"), "a.h5", "same run file"});
        cases.push_back({kind + " " + quoted(dir_ / "a.h5") + " " + quoted(copy), "a_copy.h5", "same run file"});
        cases.push_back({kind + " " + quoted(dir_ / "b.h5") + " " + quoted(link) + " " + quoted(dir_ / "a.h5"), "a.h5",
                         "same run file"});
    }
    expect_refused(cases, dir_);
    fs::remove(copy);
    fs::remove(link);
}

TEST_F(Edstat, Q6RefusesHdf5FilesThatAreNotRunFiles) {
    const fs::path foreign = dir_ / "foreign.h5";
    damaged_copy(dir_ / "fluid.h5", foreign, [](hid_t f) {
        ASSERT_GE(H5Ldelete(f, "/h5md", H5P_DEFAULT), 0);
        ASSERT_GE(H5Ldelete(f, "/parameters", H5P_DEFAULT), 0);
    });
    expect_refused({{"q6 " + quoted(foreign), "foreign.h5", "not an edsim run file"}}, dir_);
    fs::remove(foreign);
}

TEST_F(Edstat, InputPathsThatAreNotRegularFilesAreRefused) {
    const fs::path fifo = dir_ / "in.fifo", folder = dir_ / "folder.h5";
    fs::remove(fifo);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
    fs::create_directories(folder);
    std::vector<BadInput> cases;
    for (const std::string kind : {"vacf", "summary", "q6"}) {
        cases.push_back({kind + " ''", "run file", "empty"});
        cases.push_back({kind + " " + quoted(dir_ / "missing.h5"), "missing.h5", "cannot read"});
        cases.push_back({kind + " " + quoted(folder), "folder.h5", "directory"});
        cases.push_back({kind + " " + quoted(fifo), "in.fifo", "not a regular file"});
    }
    cases.push_back({"fit " + quoted(fifo) + " --column psi --auto", "in.fifo", "not a regular file"});
    cases.push_back({"fit " + quoted(folder) + " --column psi --auto", "folder.h5", "directory"});
    cases.push_back({"fit '' --column psi --auto", "table", "empty"});
    expect_refused(cases, dir_);
    fs::remove(fifo);
    fs::remove(folder);
}

TEST_F(Edstat, FitRefusesDamagedTablesNamingTheFileAndLine) {
    const fs::path vacf = dir_ / "fit_source.tsv";
    ASSERT_EQ(run_status(edstat("vacf " + quoted(dir_ / "a.h5") + " -o " + quoted(vacf))), 0);
    const std::string text = file_bytes(vacf);
    std::vector<std::string> lines;
    for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
        lines.push_back(text.substr(start, end - start));
    std::size_t header = 0;
    while (lines[header][0] == '#') ++header;  // lines[header] is the header row; data from header + 1
    auto write = [&](const std::string& name, const std::vector<std::string>& content, bool final_newline = true) {
        std::string joined;
        for (std::size_t k = 0; k < content.size(); ++k) joined += content[k] + (k + 1 < content.size() || final_newline ? "\n" : "");
        std::ofstream(dir_ / name, std::ios::binary) << joined;
        return dir_ / name;
    };
    auto edited = [&](std::size_t line, auto change) {
        std::vector<std::string> copy = lines;
        change(copy[line]);
        return copy;
    };
    const std::size_t row = header + 5;  // a data row inside the fit window (line row + 1)
    const std::string line_of_row = "line " + std::to_string(row + 1);
    const fs::path short_row = write("short_row.tsv", edited(row, [](std::string& l) { l = l.substr(0, l.rfind('\t')); }));
    // Split a line at tabs, and join fields back.
    auto fields = [](const std::string& l) {
        std::vector<std::string> out;
        std::size_t start = 0;
        for (std::size_t tab; (tab = l.find('\t', start)) != std::string::npos; start = tab + 1) out.push_back(l.substr(start, tab - start));
        out.push_back(l.substr(start));
        return out;
    };
    auto join = [](const std::vector<std::string>& f) {
        std::string joined;
        for (std::size_t c = 0; c < f.size(); ++c) {
            if (c > 0) joined += '\t';
            joined += f[c];
        }
        return joined;
    };
    const std::vector<std::string> names = fields(lines[header]);
    auto column_index = [&](const std::string& name) {
        return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
    };
    ASSERT_LT(column_index("psi"), names.size()) << lines[header];
    const fs::path word = write("word.tsv", edited(row, [&](std::string& l) {
        std::vector<std::string> f = fields(l);
        f.at(column_index("psi")) = "0.5x";
        l = join(f);
    }));
    const fs::path cut = write("cut.tsv", std::vector<std::string>(lines.begin(), lines.begin() + row + 1), false);
    const std::size_t err_column = column_index("psi_err");
    ASSERT_LT(err_column, names.size()) << lines[header];
    std::vector<std::string> no_err_column = lines;
    for (std::size_t k = header; k < no_err_column.size(); ++k) {  // drop the column named psi_err
        std::vector<std::string> f = fields(no_err_column[k]);
        f.erase(f.begin() + static_cast<std::ptrdiff_t>(err_column));
        no_err_column[k] = join(f);
    }
    const fs::path missing = write("missing_column.tsv", no_err_column);
    const fs::path empty = write("empty.tsv", {});
    const fs::path header_only = write("header_only.tsv", std::vector<std::string>(lines.begin(), lines.begin() + header + 1));
    const fs::path notes_only = write("notes_only.tsv", std::vector<std::string>(lines.begin(), lines.begin() + header));
    const std::string fit = " --column psi --model exp --auto";
    expect_refused({{"fit " + quoted(short_row) + fit, "short_row.tsv", line_of_row},
                    {"fit " + quoted(word) + fit, "word.tsv", line_of_row},
                    {"fit " + quoted(cut) + fit, "cut.tsv", line_of_row},
                    {"fit " + quoted(missing) + fit, "missing_column.tsv", "psi_err"},
                    {"fit " + quoted(empty) + fit, "empty.tsv", "empty table"},
                    {"fit " + quoted(header_only) + fit, "header_only.tsv", "empty table"},
                    {"fit " + quoted(notes_only) + fit, "notes_only.tsv", "empty table"}},
                   dir_);
    for (const auto& path : {vacf, short_row, word, cut, missing, empty, header_only, notes_only}) fs::remove(path);
}

// ---- Tables that tools read by name ----

TEST_F(Edstat, NumpyReadsTheTableByColumnNameAndNumbersAreShortest) {
    const fs::path table = dir_ / "named.tsv";
    ASSERT_EQ(run_status(edstat("vacf " + quoted(dir_ / "a.h5") + " -o " + quoted(table))), 0);
    // genfromtxt(names=True) takes its names from the first line it reads, so the '#' notes are
    // skipped first; then the header row names the columns.
    const fs::path out = dir_ / "numpy.txt";
    const std::string script =
        "import numpy, sys; p = sys.argv[1]; k = sum(1 for l in open(p) if l.startswith('#')); "
        "a = numpy.genfromtxt(p, names=True, skip_header=k, delimiter='\\t'); "
        "print(a['psi'][0], a['t'][1], len(a.dtype.names))";
    ASSERT_EQ(run_status("/usr/bin/python3 -c \"" + script + "\" " + quoted(table) + " > " + quoted(out)), 0);
    // 18 named columns (t, the scaled time, 7 quantities with errors, the local exponent with its
    // error) and one jackknife replicate of psi per block: a.h5 has 20.
    EXPECT_EQ(file_bytes(out), "1.0 0.025 38\n");
    // Shortest round-trip numbers: the lag 0.025 is "0.025", never %.17g's "0.025000000000000001".
    const std::string text = file_bytes(table);
    EXPECT_NE(text.find("\n0.025\t"), std::string::npos);
    EXPECT_EQ(text.find("0.025000000000000001"), std::string::npos);
    // and every number reads back exactly with the analysis' own reader
    const Rows t = read_table(table);
    EXPECT_EQ(t.at(1, "t"), 0.025);
    fs::remove(table);
    fs::remove(out);
}

TEST_F(Edstat, VersionNamesTheToolsVersion) {
    const fs::path out = dir_ / "version.txt";
    ASSERT_EQ(run_status(edstat("--version > " + quoted(out))), 0);
    const std::string text = file_bytes(out);
    EXPECT_EQ(text.rfind("edstat ", 0), 0u) << text;
    EXPECT_GT(text.size(), std::string("edstat \n").size()) << text;
}

TEST_F(Edstat, AWriteThatFailsExitsFourAndLeavesNothing) {
    // A file-size limit of 1 KiB makes the table's write fail, as a full disk would; edstat
    // ignores SIGXFSZ itself, so the write fails with EFBIG instead of killing the process.
    const fs::path output = dir_ / "too_big.tsv";
    std::string err;
    const std::string command = "/bin/bash -c \"ulimit -f 1; " +
                                edstat("vacf " + quoted(dir_ / "a.h5") + " -o " + quoted(output)) + "\"";
    EXPECT_EQ(run_status(command, &err), 4) << err;
    EXPECT_NE(err.find("too_big.tsv"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(output));
    EXPECT_TRUE(leftovers(dir_).empty());
}
