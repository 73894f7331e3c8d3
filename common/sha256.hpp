// SHA-256 through OpenSSL's libcrypto (EVP), so that every run file can carry the hash of its config
// and a checkpoint of a large system is checksummed at memory speed: a signal's grace period (Slurm
// gives 30 s) must cover saving the state. The input is read in place, never copied.
#pragma once

#include <string>
#include <string_view>

namespace common {

std::string sha256_hex(std::string_view data);

// The SHA-256 of a file's bytes, read in pieces (a start file may be a run file of gigabytes);
// throws std::runtime_error when the file cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace common
