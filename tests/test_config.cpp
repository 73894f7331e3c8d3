// The config contract: every key named in its error, ranges enforced, canonical text round-trips.
#include <gtest/gtest.h>

#include "config_file.hpp"

using edmd::ConfigError;
using edmd::parse_config;

namespace {

// The message of the ConfigError that `text` raises ("" when it parses).
std::string error_of(const std::string& text) {
    try {
        parse_config(text, "test.toml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Config, DefaultsParseFromEmptyText) {
    const auto c = parse_config("", "empty.toml");
    EXPECT_EQ(c.particles, 500);
    EXPECT_DOUBLE_EQ(c.packing_fraction, 0.5);
    EXPECT_DOUBLE_EQ(c.restitution, 1.0);
    EXPECT_EQ(c.production_collisions(), 100000000);
}

TEST(Config, CanonicalTextRoundTrips) {
    auto c = parse_config("[system]\npacking_fraction = 0.59\n[dynamics]\nrestitution = 0.9\nshear_rate = 1\n"
                          "[run]\nseed = 42\nproduction = 2e3\n",
                          "a.toml");
    const auto again = parse_config(edmd::config_text(c), "b.toml");
    EXPECT_EQ(edmd::config_text(again), edmd::config_text(c));
    EXPECT_DOUBLE_EQ(again.packing_fraction, 0.59);
    EXPECT_EQ(again.seed, 42);
    EXPECT_DOUBLE_EQ(again.shear_rate, 1.0);
}

TEST(Config, ErrorsNameTheKeyAndTheRange) {
    struct Case {
        std::string text, must_contain;
    };
    const std::vector<Case> cases = {
        {"[system]\npacking_fraction = 0.8\n", "[system] packing_fraction = 0.8 is outside the allowed range [0.001, 0.7]"},
        {"[system]\npacking_fraction = 0\n", "packing_fraction"},
        {"[dynamics]\nrestitution = 1.2\n", "[dynamics] restitution = 1.2 is outside the allowed range (0, 1]"},
        {"[dynamics]\nrestitution = 0\n", "[dynamics] restitution"},
        {"[system]\nparticles = 400\n", "[system] particles = 400 is not 4k^3"},
        {"[dynamics]\nshear_rate = -1\n", "[dynamics] shear_rate = -1.0 is outside the allowed range [0, 100]"},
        {"[run]\nproduction = -5\n", "[run] production"},
        {"[run]\nequilibration = -1\n", "[run] equilibration"},
        {"[dynamics]\ntc_time = -1e-3\n", "[dynamics] tc_time"},
        {"[run]\nblocks = 0\n", "[run] blocks"},
        {"[dynamics]\nrestitusion = 0.9\n", "unknown key [dynamics] restitusion"},
        {"[sytem]\nparticles = 500\n", "unknown section or key 'sytem'"},
        {"[system]\nparticles = \"many\"\n", "[system] particles must be a whole number"},
        {"[system]\nstart = \"random\"\n", "[system] start = \"random\" is not allowed"},
        {"[system\nparticles = 500\n", "malformed TOML at line 1"},
        {"[system]\nparticles = 32\npacking_fraction = 0.7\n", "box edge"},
        {"[run]\nproduction = 0.001\nblocks = 10\n", "[run] blocks = 10 is more than"},
        {"[sample]\ninterval = 0\n", "[sample] interval = 0.0 is outside the allowed range (0, inf)"},
        {"[sample]\ninterval = -0.1\n", "[sample] interval"},
        {"[sample]\ncorrelator = \"fast\"\n", "[sample] correlator = \"fast\" is not allowed"},
        {"[sample]\nmultitau_points = 15\n", "[sample] multitau_points = 15 must be a multiple"},
        {"[system]\nstart = \"compressed\"\npacking_fraction = 0.65\n", "beyond what the compressed start reaches"},
        {"[system]\ngrowth_rate = 0\n", "[system] growth_rate = 0.0 is outside the allowed range (0, 1]"},
        {"[scene]\ngeometry = \"slab\"\n", "[scene] geometry = \"slab\" is not allowed; allowed \"periodic\", \"channel\""},
        {"[scene]\ngravity = 2\n", "[scene] gravity is read only with [scene] geometry = \"channel\""},
        {"[scene]\ngeometry = \"channel\"\ngravity = -1\n", "[scene] gravity = -1.0 is outside the allowed range [0, 1000]"},
        {"[scene]\ngeometry = \"channel\"\nrough_wall = \"glued\"\n", "[scene] rough_wall = \"glued\" is not allowed"},
        {"[scene]\ngeometry = \"channel\"\n", "[sample] correlator = \"multitau\" (the channel's psi comes from its camera"},
        {"[scene]\ngeometry = \"channel\"\n[sample]\ncorrelator = \"off\"\n[dynamics]\nshear_rate = 1\n",
         "[dynamics] shear_rate = 1.0 (the channel is sheared by gravity"},
    };
    for (const auto& c : cases) {
        const std::string message = error_of(c.text);
        EXPECT_NE(message.find(c.must_contain), std::string::npos)
            << "config:\n" << c.text << "gave: '" << message << "'\nexpected it to contain: " << c.must_contain;
        EXPECT_EQ(message.rfind("test.toml: ", 0), 0u) << "the message must name the file: " << message;
    }
}

TEST(Config, EveryKeyIsDocumented) {
    edmd::RunConfig file_start, filmed, channel;
    file_start.start = "file";
    filmed.camera_frames = 1;
    channel.geometry = "channel";
    for (const auto& k : edmd::config_keys()) {
        EXPECT_FALSE(k.unit.empty()) << k.name;
        EXPECT_FALSE(k.allowed.empty()) << k.name;
        EXPECT_FALSE(k.meaning.empty()) << k.name;
        // The keys of a file start appear in the text of file starts only (test_start_file.cpp),
        // the camera's in the text of runs with a camera only, the channel's in the text of channels
        // only, so that other configs read and hash as they did before these keys.
        const std::string shown_value = k.camera_only && k.name == "camera_frames" ? "1"
                                        : k.channel_only && k.name == "geometry"   ? "\"channel\""
                                                                                   : k.default_value;
        const std::string line = k.name + " = " + shown_value;
        const edmd::RunConfig& shown = k.file_start_only ? file_start
                                       : k.camera_only   ? filmed
                                       : k.channel_only  ? channel
                                                         : edmd::RunConfig{};
        EXPECT_NE(edmd::config_text(shown).find(line), std::string::npos) << k.name;
        if (k.file_start_only || k.camera_only || k.channel_only) {
            EXPECT_EQ(edmd::config_text(edmd::RunConfig{}).find(k.name + " = "), std::string::npos) << k.name;
        }
    }
}

// The keys of start = "file" are refused by other starts, so no config means something it does not do.
TEST(Config, FileStartKeysNeedAFileStart) {
    for (const std::string line : {"start_file = \"a.xyz\"", "start_frame = 0", "start_file_sha256 = \"\""}) {
        const std::string message = error_of("[system]\n" + line + "\n");
        EXPECT_NE(message.find("is read only with [system] start = \"file\""), std::string::npos) << message;
    }
    EXPECT_NE(error_of("[system]\nstart = \"file\"\n").find("needs [system] start_file"), std::string::npos);
}

// The automatic shell (config.hpp): 2.8 √λ while the state fits in the cache, 4.5 √λ beyond it in
// a fluid (φ < 0.545), never above 0.9; a shell set in the config is used as it is, and shear
// always takes cells.
TEST(Config, AutomaticShellWidensBeyondTheCacheInAFluid) {
    auto shell = [](int particles, double phi, const std::string& more) {
        return edmd::neighbour_shell_for(parse_config("[system]\nparticles = " + std::to_string(particles) +
                                                          "\npacking_fraction = " + std::to_string(phi) +
                                                          "\n[sample]\nsnapshot_interval = 1e4\n" + more,
                                                      "shell.toml"));
    };
    for (const double phi : {0.45, 0.5, 0.54, 0.55, 0.59}) {
        const double in_cache = shell(32000, phi, ""), beyond = shell(256000, phi, "");
        EXPECT_GT(in_cache, 0.0) << phi;
        EXPECT_LE(beyond, 0.9) << phi;
        EXPECT_DOUBLE_EQ(beyond, phi < 0.545 ? std::min(0.9, in_cache * 4.5 / 2.8) : in_cache) << phi;
        EXPECT_DOUBLE_EQ(shell(256000, phi, "[run]\nneighbour_shell = 0.5\n"), 0.5) << phi;
        EXPECT_EQ(shell(256000, phi, "[dynamics]\nshear_rate = 1\n"), 0.0) << phi;
    }
    EXPECT_EQ(shell(4000, 0.5, ""), shell(32000, 0.5, ""));  // the rule depends on N only at the cache
}
