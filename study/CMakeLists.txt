# edpreset: expands a study preset into run configs and a make fragment (orchestration only).
add_executable(edpreset preset.cpp)
target_link_libraries(edpreset PRIVATE PkgConfig::TOMLPP)
