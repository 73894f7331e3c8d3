// SHA-256 through OpenSSL's libcrypto (EVP), so that every run file can carry the hash of its config
// and a checkpoint of a large system is checksummed at memory speed: a signal's grace period (Slurm
// gives 30 s) must cover saving the state. The input is read in place, never copied.
#pragma once

#include <string>
#include <string_view>

namespace common {

std::string sha256_hex(std::string_view data);

}  // namespace common
