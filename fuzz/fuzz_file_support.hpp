#pragma once
// For the file-reader harnesses: the readers take a path (they name the file in their errors),
// so each input is written to a private file in /dev/shm first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace perilune::fuzzing {

inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* extension) {
  static const std::string path = "/dev/shm/perilune-fuzz-" + std::to_string(getpid()) + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace perilune::fuzzing
