#include "input_files.hpp"

#include <sys/stat.h>

#include <fstream>
#include <iterator>

#include "output_file.hpp"
#include "run_data.hpp"
#include "sha256.hpp"

namespace analysis {

namespace {

struct FileIdentity {
    dev_t device = 0;
    ino_t inode = 0;
    off_t size = 0;
    std::string hash;  // of the content, computed when another input has the same size
};

FileIdentity identity_of(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) throw InputError(path + ": cannot read it");
    return {info.st_dev, info.st_ino, info.st_size, {}};
}

std::string content_hash(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw InputError(path + ": cannot read it (an I/O error)");
    return common::sha256_hex(bytes);
}

// Same inode, or same size and same bytes: files of different sizes are never hashed.
bool same_input(const std::string& a, FileIdentity& ia, const std::string& b, FileIdentity& ib) {
    if (ia.device == ib.device && ia.inode == ib.inode) return true;
    if (ia.size != ib.size) return false;
    if (ia.hash.empty()) ia.hash = content_hash(a);
    if (ib.hash.empty()) ib.hash = content_hash(b);
    return ia.hash == ib.hash;
}

}  // namespace

void check_input_files(const std::vector<std::string>& paths, const std::string& role) {
    std::vector<FileIdentity> seen;
    for (std::size_t k = 0; k < paths.size(); ++k) {
        try {
            common::check_input_file(paths[k], role);
        } catch (const common::BadPath& e) {
            throw InputError(e.what());
        }
        seen.push_back(identity_of(paths[k]));
        for (std::size_t j = 0; j < k; ++j)
            if (same_input(paths[j], seen[j], paths[k], seen[k]))
                throw InputError(paths[k] + ": the same " + role + " as " + paths[j] +
                                 " (given twice, a link or a copy); each run counts once");
    }
}

}  // namespace analysis
