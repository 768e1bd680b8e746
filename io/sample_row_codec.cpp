#include "io/sample_row_codec.hpp"

#include <cstdint>
#include <cstring>
#include <string>

#include "io/byte_buffer.hpp"

namespace perilune::io {

namespace {

void put_row(ByteWriter& w, const SampleRow& r) {
  w.put(static_cast<std::uint64_t>(r.index));
  w.put(static_cast<std::int8_t>(r.status));
  w.put(r.wall_seconds);
  w.put_string(r.stop_event);
  w.put_string(r.message);
  w.put_array(r.values);
  w.put(static_cast<std::uint32_t>(r.trajectory.size()));
  for (const auto& v : r.trajectory) w.put_array(v);
}

}  // namespace

std::vector<char> encode_rows(std::span<const SampleRow> rows) {
  ByteWriter w;
  w.put(static_cast<std::uint32_t>(rows.size()));
  for (const SampleRow& r : rows) put_row(w, r);
  return std::move(w.data());
}

void RowEncoder::add(const SampleRow& r) {
  if (w_.data().empty()) w_.put(std::uint32_t{0});  // the count, set by take()
  put_row(w_, r);
  ++rows_;
}

std::vector<char> RowEncoder::take() {
  if (w_.data().empty()) w_.put(std::uint32_t{0});
  const std::uint32_t n = static_cast<std::uint32_t>(rows_);
  std::memcpy(w_.data().data(), &n, sizeof n);
  std::vector<char> out = std::move(w_.data());
  w_.data().clear();
  rows_ = 0;
  return out;
}

std::vector<SampleRow> decode_rows(std::span<const char> bytes) {
  ByteReader rd(bytes);
  const std::uint32_t n = rd.get<std::uint32_t>();
  std::vector<SampleRow> rows;
  rows.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    SampleRow r;
    r.index = static_cast<std::size_t>(rd.get<std::uint64_t>());
    const auto status = rd.get<std::int8_t>();
    if (status < 0 || status > static_cast<std::int8_t>(SampleStatus::kSkipped)) throw std::runtime_error("sample row message: status " + std::to_string(status) + " out of range");
    r.status = static_cast<SampleStatus>(status);
    r.wall_seconds = rd.get<double>();
    r.stop_event = rd.get_string();
    r.message = rd.get_string();
    r.values = rd.get_array<double>();
    const std::uint32_t nv = rd.get<std::uint32_t>();
    r.trajectory.resize(nv);
    for (auto& v : r.trajectory) v = rd.get_array<float>();
    rows.push_back(std::move(r));
  }
  if (!rd.done()) throw std::runtime_error("sample row message: trailing bytes");
  return rows;
}

}  // namespace perilune::io
