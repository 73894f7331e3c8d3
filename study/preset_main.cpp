// edpreset: expands a study preset into one edsim config per run (OUTDIR/configs/<run>.toml,
// rewritten only where its text changed), OUTDIR/ladders.tsv and the make fragment OUTDIR/preset.mk.
// Exit status 2 for a preset or path it cannot use (nothing is written then), 4 when a write fails.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "output_file.hpp"
#include "preset.hpp"
#include "preset_error.hpp"
#include "tools_version.hpp"

namespace {

int report(const char* what, int status) {
    std::fprintf(stderr, "edpreset: error: %s\n", what);
    return status;
}

int expand_and_write(const std::string& preset_path, const std::string& out_dir) {
    namespace status = common::exit_status;
    try {
        preset::write_outputs(out_dir, preset::expand_preset(preset_path));
        return status::ok;
    } catch (const preset::PresetError& e) {
        return report(e.what(), status::bad_input);
    } catch (const common::BadPath& e) {
        return report(e.what(), status::bad_input);
    } catch (const common::WriteFailed& e) {
        return report(e.what(), status::write_failed);
    } catch (const common::OutputBusy& e) {
        return report(e.what(), status::busy);
    } catch (const std::exception& e) {
        return report(e.what(), status::internal_error);
    }
}

}  // namespace

int main(int argc, char** argv) {
    common::ignore_file_size_signal();
    CLI::App app{"edpreset: expands a study preset into run configs (OUTDIR/configs/<run>.toml, rewritten only "
                 "where changed), OUTDIR/ladders.tsv and the make fragment OUTDIR/preset.mk"};
    app.set_version_flag("--version", "edpreset " + common::tools_version());
    std::string preset_path, out_dir;
    app.add_option("preset", preset_path, "the preset (study/presets/<name>.toml)")->required();
    app.add_option("outdir", out_dir, "the output directory (out/<name>)")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? common::exit_status::ok : common::exit_status::bad_input;
    }
    return expand_and_write(preset_path, out_dir);
}
