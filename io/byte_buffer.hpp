#pragma once
// Plain byte packing in native byte order for messages between the ranks of one job (same
// binary, same architecture): values by memcpy, strings and arrays as u32 length + bytes.
// ByteReader throws std::runtime_error instead of reading past the end.
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace perilune::io {

class ByteWriter {
 public:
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
  std::vector<char>& data() { return out_; }
  const std::vector<char>& data() const { return out_; }

 private:
  // resize + memcpy rather than insert: GCC 12 reports a false -Wstringop-overflow on the latter.
  void bytes(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  std::vector<char> out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const char> in) : in_(in) {}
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
    const std::size_t n = get<std::uint32_t>(), size = n * sizeof(T);
    need(size);
    std::vector<T> v(n);
    if (size) std::memcpy(v.data(), in_.data() + pos_, size);
    pos_ += size;
    return v;
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  void need(std::size_t n) const {
    if (in_.size() - pos_ < n) throw std::runtime_error("message truncated (" + std::to_string(in_.size()) + " bytes)");
  }
  std::span<const char> in_;
  std::size_t pos_ = 0;
};

}  // namespace perilune::io
