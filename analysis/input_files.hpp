// The input files of one edstat command, checked before any work: each a readable regular file,
// and no file given twice, under another name (a link) or as a copy. A run counted twice would be
// pooled as independent blocks and shrink the error bars.
#pragma once

#include <string>
#include <vector>

namespace analysis {

// Throws InputError naming the file: empty path, missing, a directory, not a regular file, or the
// same file (same device and inode) or the same content (SHA-256) as an earlier input.
void check_input_files(const std::vector<std::string>& paths, const std::string& role);

}  // namespace analysis
