// `edstat track`, the experiment's analysis of tracked particles, on hand-made tables whose answers
// follow by hand, and on bad tables, which must be refused with exit 2 naming the row.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.hpp"
#include "h5file.hpp"
#include "table_reader.hpp"

namespace fs = std::filesystem;

namespace {

// Δt = 0.1 over frames 0 .. 10, the rough wall's plane at y = 0:
// - A (particle 1) in layer 1 at y = 1.275 (+0.01 on odd frames), x = 0.1 f (v_x = 1), z = 0.02 on
//   odd frames: one-frame velocities v_y = 0.1 (-1)^f, v_z = 0.2 (-1)^f;
// - B (particle 2) in layer 1 at y = 1.775 (+0.01 on odd frames), x = 0.2 f (v_x = 2), z = 0.02 on
//   even frames: v_y = 0.1 (-1)^f, v_z = -0.2 (-1)^f;
// - D (particle 4) at y = 2.5 (layer 2) for frames 0 .. 4, then at y = 8.5, beyond the 5 layers:
//   in layer 2 only while it is there, five frames;
// - E (particle 5) alone in layer 3 at y = 3.5, drifting slowly, x = 0.025 f: its mean flow moves
//   0.1 d in four frames.
// True velocities: v_x = 1, 2, 1 and v_y = 0.1 (-1)^f for A and B, v_z = 0 (the camera's v_z is an
// artefact of its sampling, here by construction).
struct Row {
    int frame, particle;
    double x, y, z, vx, vy, vz;
};

std::vector<Row> hand_made_rows() {
    std::vector<Row> rows;
    for (int f = 0; f <= 10; ++f) {
        const double odd = f % 2, sign = f % 2 ? -1.0 : 1.0;
        rows.push_back({f, 1, 0.1 * f, 1.275 + 0.01 * odd, 0.02 * odd, 1.0, 0.1 * sign, 0.0});
        rows.push_back({f, 2, 0.2 * f, 1.775 + 0.01 * odd, 0.02 * (1 - odd), 2.0, 0.1 * sign, 0.0});
        rows.push_back({f, 4, 0.1 * f, f <= 4 ? 2.5 : 8.5, 0.0, 1.0, 0.0, 0.0});
        rows.push_back({f, 5, 0.025 * f, 3.5, 0.0, 0.25, 0.0, 0.0});
    }
    return rows;
}

// `late`: frame 1 stamped this much after its place on the clock (every row of it).
std::string csv_of(const std::vector<Row>& rows, double late = 0.0) {
    std::ostringstream out;
    out.precision(17);
    out << "frame,particle,t,x,y,z,vx,vy,vz\n";
    for (const Row& r : rows)
        out << r.frame << ',' << r.particle << ',' << 0.1 * r.frame + (r.frame == 1 ? late : 0.0) << ',' << r.x << ',' << r.y << ',' << r.z << ','
            << r.vx << ',' << r.vy << ',' << r.vz << '\n';
    return out.str();
}

using test::run_status;

class Track : public ::testing::Test {
protected:
    void SetUp() override {
        std::string pattern = (fs::temp_directory_path() / "edstat_track_XXXXXX").string();
        ASSERT_NE(mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    int track(const std::string& arguments, std::string* err = nullptr) {
        return run_status("timeout 20 " + std::string(EDSTAT_BINARY) + " track " + arguments, dir_, err);
    }
    double at(const analysis::ReadTable& t, std::size_t row, const std::string& column) {
        for (std::size_t c = 0; c < t.columns.size(); ++c)
            if (t.columns[c] == column) return t.rows.at(row).at(c);
        ADD_FAILURE() << "no column " << column;
        return std::nan("");
    }
    fs::path dir_;
};

TEST_F(Track, AHandMadeTableGivesItsKnownProfilesPsiAndMsd) {
    const fs::path table = write("hand.csv", csv_of(hand_made_rows()));
    const fs::path out = dir_ / "out";
    ASSERT_EQ(track(table.string() + " --blocks 2 -o " + out.string()), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    // Layer 1: the mean flow of A and B, 1.5; v_x rises by 1 over the 0.5 d between them.
    EXPECT_NEAR(at(layers, 1, "mean_flow"), 1.5, 1e-12);
    EXPECT_NEAR(at(layers, 1, "strain_rate"), 2.0, 1e-9);
    // 0.1 d of travel at 1.5 d per time is 0.67 frames: one frame.
    EXPECT_EQ(at(layers, 1, "frames_per_velocity"), 1.0);
    EXPECT_EQ(at(layers, 1, "samples"), 20.0);  // frames 0 .. 9 of A and B
    EXPECT_NEAR(at(layers, 1, "density_peak"), 1.275, 1e-9);  // A's bin, the first of two equal peaks
    EXPECT_NEAR(at(layers, 2, "density_peak"), 2.525, 1e-9);
    // Layer 3: 0.1 d at 0.25 d per time takes 4 frames; E's 11 frames give 7 velocities, and psi
    // at lag j the 7 - j pairs whose later velocity also ends inside its track.
    EXPECT_NEAR(at(layers, 3, "mean_flow"), 0.25, 1e-12);
    EXPECT_EQ(at(layers, 3, "frames_per_velocity"), 4.0);
    EXPECT_NEAR(at(layers, 3, "velocity_interval"), 0.4, 1e-12);
    EXPECT_EQ(at(layers, 3, "samples"), 7.0);
    const analysis::ReadTable slow = analysis::read_table((out / "psi-layer-3.tsv").string());
    ASSERT_EQ(slow.rows.size(), 7u);
    for (std::size_t j = 0; j < slow.rows.size(); ++j) EXPECT_EQ(at(slow, j, "pairs"), 7.0 - j);
    // psi: dU_x = -+0.5 for ever (psi_xx = 1), dU_y = 0.1 (-1)^f and dU_z = +-0.2 (-1)^f alternate
    // (psi = (-1)^j); averaged over x and z, (0.25 + 0.04 (-1)^j) / 0.29.
    const analysis::ReadTable psi = analysis::read_table((out / "psi-layer-1.tsv").string());
    ASSERT_EQ(psi.rows.size(), 10u);  // lags 0 .. 9
    for (std::size_t j = 0; j < psi.rows.size(); ++j) {
        const double sign = j % 2 ? -1.0 : 1.0;
        EXPECT_EQ(at(psi, j, "pairs"), 2.0 * (10 - j));
        EXPECT_NEAR(at(psi, j, "t"), 0.1 * j, 1e-12);
        EXPECT_NEAR(at(psi, j, "strain"), 0.2 * j, 1e-9);
        EXPECT_NEAR(at(psi, j, "psi_xx"), 1.0, 1e-9);
        EXPECT_NEAR(at(psi, j, "psi_yy"), sign, 1e-9);
        EXPECT_NEAR(at(psi, j, "psi_zz"), sign, 1e-9);
        EXPECT_NEAR(at(psi, j, "psi_xz"), (0.25 + 0.04 * sign) / 0.29, 1e-9);
        // The same in every block: no error, where both blocks hold pairs (origins up to 9 - j, the
        // second block's from frame 6); beyond, one block holds them all and the error is unknown.
        if (j <= 3) EXPECT_LT(at(psi, j, "psi_xz_err"), 1e-9);
        else EXPECT_TRUE(std::isnan(at(psi, j, "psi_xz_err")));
        // The true velocities have no z fluctuation: psi averaged over x and z is psi_xx.
        EXPECT_NEAR(at(psi, j, "true_psi_xz"), 1.0, 1e-9);
        EXPECT_NEAR(at(psi, j, "true_psi_yy"), sign, 1e-9);
    }
    EXPECT_NEAR(at(layers, 1, "psi_min"), 0.21 / 0.29, 1e-9);
    EXPECT_TRUE(std::isnan(at(layers, 1, "decay_strain")));  // never below 1/e
    EXPECT_NEAR(at(layers, 1, "true_psi_min"), 1.0, 1e-9);
    // MSD: affine-free x of A and B is -+0.05 j, y and z alternate by 0.01 and 0.02.
    const analysis::ReadTable msd = analysis::read_table((out / "msd-layer-1.tsv").string());
    ASSERT_EQ(msd.rows.size(), 11u);
    for (std::size_t j = 0; j < msd.rows.size(); ++j) {
        EXPECT_EQ(at(msd, j, "pairs"), 2.0 * (11 - j));
        EXPECT_NEAR(at(msd, j, "msd_x"), 0.0025 * j * j, 1e-12);
        EXPECT_NEAR(at(msd, j, "msd_y"), j % 2 ? 1e-4 : 0.0, 1e-12);
        EXPECT_NEAR(at(msd, j, "msd_z"), j % 2 ? 4e-4 : 0.0, 1e-12);
    }
    // D counts in layer 2 only for its five frames there: no pair spans its leaving.
    const analysis::ReadTable d = analysis::read_table((out / "msd-layer-2.tsv").string());
    ASSERT_EQ(d.rows.size(), 5u);
    for (std::size_t j = 0; j < d.rows.size(); ++j) EXPECT_EQ(at(d, j, "pairs"), 5.0 - j);
    // The density: A spends every frame in the bin of s = 1.275, 1 sphere per frame over 0.05 d.
    const analysis::ReadTable density = analysis::read_table((out / "density.tsv").string());
    EXPECT_NEAR(at(density, 25, "s"), 1.275, 1e-12);
    EXPECT_NEAR(at(density, 25, "density"), 20.0, 1e-9);
    EXPECT_EQ(at(density, 24, "density"), 0.0);
    // The profile: A's one-frame v_x in its bin, B's in its.
    const analysis::ReadTable profile = analysis::read_table((out / "profile.tsv").string());
    EXPECT_NEAR(at(profile, 5, "vx"), 1.0, 1e-12);
    EXPECT_NEAR(at(profile, 7, "vx"), 2.0, 1e-12);
    EXPECT_EQ(at(profile, 5, "samples"), 10.0);
}

TEST_F(Track, TheSameTableAsHdf5GivesTheSameNumbers) {
    const std::vector<Row> rows = hand_made_rows();
    const fs::path csv = write("hand.csv", csv_of(rows)), h5 = dir_ / "hand.h5";
    {
        const common::h5::Handle file = common::h5::create_file(h5.string());
        std::vector<std::int64_t> frame, particle;
        std::vector<double> t, x, y, z, vx, vy, vz;
        for (const Row& r : rows) {
            frame.push_back(r.frame), particle.push_back(r.particle), t.push_back(0.1 * r.frame);
            x.push_back(r.x), y.push_back(r.y), z.push_back(r.z), vx.push_back(r.vx), vy.push_back(r.vy), vz.push_back(r.vz);
        }
        const std::vector<hsize_t> length = {rows.size()};
        common::h5::write(file, "frame", frame, length);
        common::h5::write(file, "particle", particle, length);
        for (const auto& [name, values] : {std::pair{"t", &t}, {"x", &x}, {"y", &y}, {"z", &z}, {"vx", &vx}, {"vy", &vy}, {"vz", &vz}})
            common::h5::write(file, name, *values, length);
    }
    ASSERT_EQ(track(csv.string() + " --blocks 2 -o " + (dir_ / "from_csv").string()), 0);
    ASSERT_EQ(track(h5.string() + " --blocks 2 -o " + (dir_ / "from_h5").string()), 0);
    for (const char* name : {"layers.tsv", "psi-layer-1.tsv", "msd-layer-2.tsv", "profile.tsv", "density.tsv"}) {
        const analysis::ReadTable a = analysis::read_table((dir_ / "from_csv" / name).string());
        const analysis::ReadTable b = analysis::read_table((dir_ / "from_h5" / name).string());
        ASSERT_EQ(a.rows.size(), b.rows.size()) << name;
        for (std::size_t r = 0; r < a.rows.size(); ++r)
            for (std::size_t c = 0; c < a.rows[r].size(); ++c)
                EXPECT_TRUE(a.rows[r][c] == b.rows[r][c] || (std::isnan(a.rows[r][c]) && std::isnan(b.rows[r][c])))
                    << name << " row " << r << " column " << a.columns[c];
    }
}

TEST_F(Track, BadTablesExitTwoNamingTheRowAndWriteNothing) {
    const std::string good = csv_of(hand_made_rows());
    auto replaced = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        text.replace(text.find(from), from.size(), to);
        return text;
    };
    // Row 5 is frame 1, particle 1 (rows count from 1 after the header; four particles a frame).
    const std::string row5 = "1,1,0.10000000000000001,";
    const struct {
        std::string name, text, message;
    } cases[] = {
        {"missing_column", replaced("frame,particle,t,x,y,z", "frame,particle,t,x,y"), "no column 'z'"},
        {"some_velocities", replaced(",vx,vy,vz", ",vx,vy,speed"), "only some are columns"},
        {"duplicate", replaced(row5, "0,1,0,"), "row 5 (line 6): particle 1 in frame 0 again (first at row 1)"},
        {"unsorted", good + "3,9,0.3,0,0,0,0,0,0\n", "row 45 (line 46): frame 3 after frame 10"},
        {"not_a_number", replaced(row5, "1,1,0.1x,"), "row 5 (line 6): column t holds '0.1x', not a number"},
        {"not_an_integer", replaced(row5, "1.5,1,0.1,"), "row 5 (line 6): column frame holds '1.5', not an integer"},
        {"short_row", good + "11,1,1.1,0,0\n", "row 45 (line 46): 5 fields, the header names 9"},
        {"two_times_in_a_frame", replaced(row5, "1,1,0.13,"), "row 6 (line 7): t = 0.1, but frame 1 began at t = 0.13"},
        {"off_the_clock", csv_of(hand_made_rows(), 0.03), "row 5 (line 6): frame 1 at t = 0.13, off the uniform frame clock"},
        {"empty", "frame,particle,t,x,y,z\n", "no rows"},
        // Comment and blank lines do not count as rows, but the line number names where to look.
        {"after_comments", std::string("\xEF\xBB\xBF# a tracker's note\n\n") + replaced(row5, "1,1,0.1x,"),
         "row 5 (line 8): column t holds '0.1x'"},
    };
    for (const auto& c : cases) {
        const fs::path table = write(c.name + ".csv", c.text), out = dir_ / ("out_" + c.name);
        std::string err;
        EXPECT_EQ(track(table.string() + " --blocks 2 -o " + out.string(), &err), 2) << c.name << ": " << err;
        EXPECT_NE(err.find(table.string()), std::string::npos) << c.name << ": " << err;
        EXPECT_NE(err.find(c.message), std::string::npos) << c.name << ": " << err;
        EXPECT_FALSE(fs::exists(out)) << c.name;
        EXPECT_FALSE(fs::exists(out.string() + ".partial")) << c.name;
    }
}

// A frame missing from the table (a gap) is not counted as a frame that saw nobody.
TEST_F(Track, AMissingFrameIsAGapNotAnEmptyFrame) {
    std::vector<Row> rows;
    for (const Row& r : hand_made_rows())
        if (r.frame != 5) rows.push_back(r);
    const fs::path table = write("gap.csv", csv_of(rows)), out = dir_ / "gap";
    ASSERT_EQ(track(table.string() + " --blocks 2 -o " + out.string()), 0);
    const analysis::ReadTable density = analysis::read_table((out / "density.tsv").string());
    EXPECT_NEAR(at(density, 25, "density"), 20.0, 1e-9);  // A in its bin in each of the 10 frames there are
    // No pair spans the gap: A and B have stretches of 5 frames (0 .. 4) and 5 (6 .. 10).
    const analysis::ReadTable msd = analysis::read_table((out / "msd-layer-1.tsv").string());
    ASSERT_EQ(msd.rows.size(), 5u);
    EXPECT_EQ(at(msd, 0, "pairs"), 20.0);
}

TEST_F(Track, AnOutputThatExistsIsRefusedAndLeftAsItWas) {
    const fs::path table = write("hand.csv", csv_of(hand_made_rows())), out = dir_ / "out";
    fs::create_directory(out);
    std::ofstream(out / "mine.txt") << "a user's file";
    std::string err;
    EXPECT_EQ(track(table.string() + " --blocks 2 -o " + out.string(), &err), 2);
    EXPECT_NE(err.find("exists"), std::string::npos) << err;
    EXPECT_TRUE(fs::exists(out / "mine.txt"));
    EXPECT_FALSE(fs::exists(out / "layers.tsv"));
}

}  // namespace

namespace {

// A layer holding a triangular lattice in the vorticity plane (8 rows of 7, spacing L/7, the rows
// L/8 apart: 0.875 of the spacing, within 1 % of the ideal sqrt(3)/2; an even number of rows keeps
// the rows' alternating shift across the periodic seam) and a layer of random centres, both at rest.
TEST_F(Track, PlanarBondOrderPerLayerTellsALatticeFromRandomCentres) {
    const double L = 8.0;
    std::ostringstream csv;
    csv.precision(17);
    csv << "frame,particle,t,x,y,z\n";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> uniform(0.0, L);
    std::vector<std::array<double, 2>> random_centres(56);
    for (auto& c : random_centres) c = {uniform(rng), uniform(rng)};
    for (int f = 0; f < 20; ++f) {
        int id = 0;
        for (int row = 0; row < 8; ++row)
            for (int col = 0; col < 7; ++col)
                csv << f << ',' << id++ << ',' << 0.1 * f << ',' << (col + 0.5 * (row % 2)) * L / 7 << ",1.5," << row * L / 8 << '\n';
        for (const auto& c : random_centres) csv << f << ',' << id++ << ',' << 0.1 * f << ',' << c[0] << ",2.5," << c[1] << '\n';
    }
    const fs::path table = write("planes.csv", csv.str()), out = dir_ / "planes";
    ASSERT_EQ(track(table.string() + " --blocks 2 --box 8 --q6-every 5 -o " + out.string()), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    EXPECT_GT(at(layers, 1, "q6_xz"), 0.95);
    EXPECT_GT(at(layers, 1, "psi6_squared_xz"), 0.9);
    // Random centres: psi6^2 near 0 (a single pattern, so no error bar to speak of), q6 at its floor.
    EXPECT_LT(std::fabs(at(layers, 2, "psi6_squared_xz")), 0.05);
    EXPECT_LT(at(layers, 2, "q6_xz"), 0.25);
    EXPECT_TRUE(std::isnan(at(layers, 3, "q6_xz")));  // an empty layer
}

}  // namespace

namespace {

// Without --box the planes are open (a camera's window): a triangular lattice layer of 16 x 12
// (spacing 1, rows sqrt(3)/2 apart) still shows q6 = 1 from the bonds of its centres 2 d inside
// the window, where the hull's spurious edges do not reach.
TEST_F(Track, AnOpenWindowsLatticeLayerShowsItsOrderAwayFromTheEdges) {
    std::ostringstream csv;
    csv.precision(17);
    csv << "frame,particle,t,x,y,z\n";
    for (int f = 0; f < 10; ++f) {
        int id = 0;
        for (int row = 0; row < 12; ++row)
            for (int col = 0; col < 16; ++col)
                csv << f << ',' << id++ << ',' << 0.1 * f << ',' << col + 0.5 * (row % 2) << ",1.5," << row * std::sqrt(3.0) / 2
                    << '\n';
    }
    const fs::path table = write("open.csv", csv.str()), out = dir_ / "open";
    ASSERT_EQ(track(table.string() + " --blocks 2 --q6-every 1 --open-window -o " + out.string()), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    EXPECT_GT(at(layers, 1, "q6_xz"), 0.999);
    EXPECT_GT(at(layers, 1, "psi6_squared_xz"), 0.999);
    // Without --open-window (or a box) no q6: unwrapped periodic centres would bond a period apart.
    const fs::path plain = dir_ / "open-plain";
    ASSERT_EQ(track(table.string() + " --blocks 2 -o " + plain.string()), 0);
    const analysis::ReadTable without = analysis::read_table((plain / "layers.tsv").string());
    EXPECT_EQ(std::find(without.columns.begin(), without.columns.end(), "q6_xz"), without.columns.end());
}

// The walls leave the shear plane's triangulation a hull along the wall layer: a zigzag row by the
// wall (y = 1.0 at even x, 1.4 at odd x, nothing below or above) has hull edges 2 d long at
// theta = 0 between spheres that are no neighbours. Its true bonds lie at +-21.8 degrees, so q6 =
// |cos(6 x 21.8 deg)| = 0.6547; the hull's edges, were they counted, would pull it to 0.17.
TEST_F(Track, TheShearPlaneLeavesOutTheHullsEdgesAlongTheWall) {
    std::ostringstream csv;
    csv.precision(17);
    csv << "frame,particle,t,x,y,z\n";
    for (int f = 0; f < 10; ++f)
        for (int id = 0; id < 16; ++id) csv << f << ',' << id << ',' << 0.1 * f << ',' << id << ',' << (id % 2 ? 1.4 : 1.0) << ",0.5\n";
    const fs::path table = write("zigzag.csv", csv.str()), out = dir_ / "zigzag";
    ASSERT_EQ(track(table.string() + " --blocks 2 --box 16 --q6-every 1 -o " + out.string()), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    EXPECT_NEAR(at(layers, 1, "q6_xy"), std::fabs(std::cos(6.0 * std::atan(0.4))), 1e-9);
}

// The shear plane (x-y): a triangular lattice across the channel in one slab of z, periodic in x
// with the box and open in y (the walls): every bond of the layer's centres, those along the
// lattice's bottom row by the wall included, lies at a multiple of 60 degrees.
TEST_F(Track, TheShearPlanesOrderComesFromSlabsAcrossTheChannel) {
    std::ostringstream csv;
    csv.precision(17);
    csv << "frame,particle,t,x,y,z\n";
    for (int f = 0; f < 10; ++f) {
        int id = 0;
        for (int row = 0; row < 8; ++row)
            for (int col = 0; col < 16; ++col)
                csv << f << ',' << id++ << ',' << 0.1 * f << ',' << col + 0.5 * (row % 2) << ',' << 1.0 + row * std::sqrt(3.0) / 2
                    << ",0.5\n";
    }
    const fs::path table = write("shear-plane.csv", csv.str()), out = dir_ / "shear-plane";
    ASSERT_EQ(track(table.string() + " --blocks 2 --box 16 --q6-every 1 -o " + out.string()), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    EXPECT_GT(at(layers, 1, "q6_xy"), 0.999);
    EXPECT_GT(at(layers, 3, "psi6_squared_xy"), 0.999);
}

// --noise adds the camera's Gaussian: spheres at rest then move by noise alone, and their MSD per
// direction is 2 sigma^2 at every lag (500 spheres x 39 pairs a lag: 5 % statistical error at most;
// the tolerance is 15 %). --velocity-frames fixes the displacement interval of every layer.
TEST_F(Track, NoiseAddsItsVarianceAndTheVelocityIntervalCanBeFixed) {
    std::ostringstream csv;
    csv.precision(17);
    csv << "frame,particle,t,x,y,z\n";
    for (int f = 0; f < 40; ++f)
        for (int id = 0; id < 500; ++id) csv << f << ',' << id << ',' << 0.1 * f << ',' << (id % 25) * 1.2 << ",1.5," << (id / 25) * 1.2 << '\n';
    const fs::path table = write("still.csv", csv.str()), out = dir_ / "still";
    ASSERT_EQ(track(table.string() + " --blocks 4 --layers 3 --noise 0.05 --noise-seed 3 --velocity-frames 3 -o " + out.string()), 0);
    const analysis::ReadTable msd = analysis::read_table((out / "msd-layer-1.tsv").string());
    for (std::size_t lag : {1u, 5u, 20u})
        for (const char* column : {"msd_x", "msd_y", "msd_z"}) EXPECT_NEAR(at(msd, lag, column), 2 * 0.05 * 0.05, 0.15 * 0.005) << column << " " << lag;
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(at(layers, k, "frames_per_velocity"), 3.0);
}

}  // namespace
