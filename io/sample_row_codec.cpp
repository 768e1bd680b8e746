#include "io/sample_row_codec.hpp"

#include <cstdint>
#include <cstring>
#include <string>

namespace perilune::io {
namespace {

class Writer {
 public:
  explicit Writer(std::vector<char>& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    bytes(&v, sizeof(T));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    put(static_cast<std::uint32_t>(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }

 private:
  // resize + memcpy rather than insert: GCC 12 reports a false -Wstringop-overflow on the latter.
  void bytes(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  std::vector<char>& out_;
};

class Reader {
 public:
  explicit Reader(std::span<const char> in) : in_(in) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string get_string() {
    const std::uint32_t n = get<std::uint32_t>();
    need(n);
    std::string s(in_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> get_array() {
    const std::uint32_t n = get<std::uint32_t>();
    need(static_cast<std::size_t>(n) * sizeof(T));
    std::vector<T> v(n);
    std::memcpy(v.data(), in_.data() + pos_, static_cast<std::size_t>(n) * sizeof(T));
    pos_ += static_cast<std::size_t>(n) * sizeof(T);
    return v;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  void need(std::size_t n) const {
    if (in_.size() - pos_ < n) throw std::runtime_error("sample row message truncated (" + std::to_string(in_.size()) + " bytes)");
  }
  std::span<const char> in_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<char> encode_rows(std::span<const SampleRow> rows) {
  std::vector<char> out;
  Writer w(out);
  w.put(static_cast<std::uint32_t>(rows.size()));
  for (const SampleRow& r : rows) {
    w.put(static_cast<std::uint64_t>(r.index));
    w.put(static_cast<std::int8_t>(r.status));
    w.put(r.wall_seconds);
    w.put_string(r.stop_event);
    w.put_string(r.message);
    w.put_array(r.values);
    w.put(static_cast<std::uint32_t>(r.trajectory.size()));
    for (const auto& v : r.trajectory) w.put_array(v);
  }
  return out;
}

std::vector<SampleRow> decode_rows(std::span<const char> bytes) {
  Reader rd(bytes);
  const std::uint32_t n = rd.get<std::uint32_t>();
  std::vector<SampleRow> rows;
  rows.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    SampleRow r;
    r.index = static_cast<std::size_t>(rd.get<std::uint64_t>());
    const auto status = rd.get<std::int8_t>();
    if (status < 0 || status > 3) throw std::runtime_error("sample row message: status " + std::to_string(status) + " out of range");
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
