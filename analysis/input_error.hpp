// The analysis's one error for bad input, apart so that any part can throw it without the run-file
// reader.
#pragma once

#include <stdexcept>

namespace analysis {

// Bad input (a missing file, a file that is not a run file, a missing dataset): the message names it.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace analysis
