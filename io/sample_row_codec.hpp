#pragma once
// Rows of a results file as bytes, for shipping finished samples between processes (the MPI
// workers send them to the rank that writes). Layout, per row, native byte order (the ranks of
// one job run the same binary on the same architecture):
//   u64 index, i8 status, f64 wall_seconds, str stop_event, str message,
//   u32 n + n f64 values, u32 n_vars + per variable (u32 n + n f32)
// with str = u32 length + bytes; a message is u32 row count + the rows. Values travel bit for
// bit, so a row decoded on the writer equals the row its worker produced.
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

#include "io/byte_buffer.hpp"
#include "io/sample_row.hpp"

namespace perilune::io {

std::vector<char> encode_rows(std::span<const SampleRow> rows);
// The same message built one row at a time (the row journal's blocks): take() returns what
// encode_rows would for the rows added since the last take().
class RowEncoder {
 public:
  void add(const SampleRow& row);
  std::vector<char> take();
  std::size_t rows() const { return rows_; }

 private:
  ByteWriter w_;
  std::size_t rows_ = 0;
};
// Throws std::runtime_error on a truncated or malformed buffer.
std::vector<SampleRow> decode_rows(std::span<const char> bytes);

}  // namespace perilune::io
