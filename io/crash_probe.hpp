#pragma once
// Reading a damaged HDF5 file can crash the HDF5 library itself: variable-length strings
// (attributes such as campaign_toml, the message column) live in HDF5's global heap, which has
// no checksum, and HDF5 1.10 follows a damaged heap reference into a wild read or a double free.
// Perilune cannot make the library check what it does not check, so before a command relies on a
// results file it reads those strings once in a forked child process: if the child dies by a
// signal, exits with a status of its own (a sanitizer's report) or outlives `limit_seconds`, the
// file is refused as damaged (io::DamagedFile, exit status 2) and the command never crashes. A
// child that throws DamagedFile refuses the file too (a string longer than the whole file); one
// that fails with another error passes: the command's own read then reports it, with its message.
//
// Cost: one fork and one read of the file's strings (tens of microseconds on the small files
// of a campaign, about a second for the 10^7 messages of a 10^7-row file). POSIX only.
#include <filesystem>
#include <functional>
#include <string>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PERILUNE_HAS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define PERILUNE_HAS_SANITIZER 1
#endif
#endif
#ifndef PERILUNE_HAS_SANITIZER
#define PERILUNE_HAS_SANITIZER 0
#endif

namespace perilune::io {

// Whether the child's memory is bounded (1 GiB beyond the parent's): not under a sanitizer, whose
// shadow memory an address-space limit breaks.
inline constexpr bool kProbeBoundsMemory = !PERILUNE_HAS_SANITIZER;

// Runs `read` in a forked child: false when the child crashes or takes longer than limit_seconds
// (true when it returns or throws, or when no child could be forked).
bool survives_in_child(const std::function<void()>& read, double limit_seconds = 20.0);

// Runs `read` in a forked child; throws DamagedFile naming `file` and `what` when the child
// crashes, throws DamagedFile or takes longer than limit_seconds.
void probe_in_child(const std::filesystem::path& file, const std::string& what, const std::function<void()>& read,
                    double limit_seconds = 20.0);

// Reads every string attribute and every variable-length string dataset of a results file (what
// lives in the global heap); throws DamagedFile when a string claims more bytes than the file
// holds, std::runtime_error when HDF5 reports another error.
void read_every_string(const std::filesystem::path& results_file);

// Both: a results file whose strings crash the library is refused before the command reads it.
inline void refuse_if_strings_crash(const std::filesystem::path& results_file) {
  probe_in_child(results_file, "its variable-length strings (HDF5's global heap, which has no checksum)",
                 [&] { read_every_string(results_file); });
}

}  // namespace perilune::io
