// Running a command line from a test: its exit status, and what it wrote to stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace test {

// The exit status of `command` (run by the shell), -1 if it did not exit; its stderr goes to `err`
// when given, through a file in `folder` (the test's own temporary folder).
inline int run_status(const std::string& command, const std::filesystem::path& folder, std::string* err = nullptr) {
    static int calls = 0;
    const std::filesystem::path err_file = folder / ("stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls));
    const int raw = std::system((command + " 2> '" + err_file.string() + "'").c_str());
    if (err) {
        std::ifstream in(err_file);
        std::stringstream s;
        s << in.rdbuf();
        *err = s.str();
    }
    std::filesystem::remove(err_file);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace test
