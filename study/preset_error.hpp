// The one error edpreset raises for a preset it cannot use: a wrong key, a wrong type, a missing
// file, a name that cannot go into a make fragment. main() turns it into exit status 2.
#pragma once

#include <stdexcept>

namespace preset {

struct PresetError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace preset
