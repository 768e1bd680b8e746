#pragma once
// SHA-256 of a file or a string, as lowercase hex (OpenSSL's libcrypto).
#include <filesystem>
#include <string>
#include <string_view>

namespace perilune::io {

std::string sha256_hex(std::string_view bytes);
std::string sha256_file_hex(const std::filesystem::path& path);

}  // namespace perilune::io
