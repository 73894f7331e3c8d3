#include "sha256.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace common {

namespace {

using Context = std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)>;

Context begin_digest() {
    Context context(EVP_MD_CTX_new(), EVP_MD_CTX_free);
    if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1)
        throw std::runtime_error("SHA-256: libcrypto failed");
    return context;
}

void add_to_digest(const Context& context, const void* data, std::size_t size) {
    if (EVP_DigestUpdate(context.get(), data, size) != 1) throw std::runtime_error("SHA-256: libcrypto failed");
}

std::string finish_digest(const Context& context) {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(context.get(), digest, &length) != 1) throw std::runtime_error("SHA-256: libcrypto failed");
    static constexpr char hex[] = "0123456789abcdef";
    std::string out(2 * length, '0');
    for (unsigned int k = 0; k < length; ++k) {
        out[2 * k] = hex[digest[k] >> 4];
        out[2 * k + 1] = hex[digest[k] & 15];
    }
    return out;
}

}  // namespace

std::string sha256_hex(std::string_view data) {
    const Context context = begin_digest();
    add_to_digest(context, data.data(), data.size());
    return finish_digest(context);
}

std::string sha256_file_hex(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open it to take its SHA-256");
    const Context context = begin_digest();
    std::vector<char> piece(std::size_t{1} << 20);
    while (in) {
        in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
        add_to_digest(context, piece.data(), static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) throw std::runtime_error(path + ": an I/O error while taking its SHA-256");
    return finish_digest(context);
}

}  // namespace common
