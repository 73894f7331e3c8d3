# edpreset: expands a study preset into run configs and a make fragment (orchestration only).
add_executable(edpreset preset_main.cpp preset.cpp make_fragment.cpp output_files.cpp)
target_link_libraries(edpreset PRIVATE common tools_version CLI11::CLI11 PkgConfig::TOMLPP)
