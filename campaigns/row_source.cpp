#include "campaigns/row_source.hpp"

#include <algorithm>

namespace perilune::campaigns {

MemoryRowSource::MemoryRowSource(const std::vector<io::SampleRow>& rows, std::size_t n_samples, const io::ResultSchema& schema)
    : by_index_(n_samples, nullptr), schema_(schema) {
  for (const io::SampleRow& r : rows)
    if (r.index < n_samples) by_index_[r.index] = &r;
}

std::vector<io::SampleStatus> MemoryRowSource::statuses(std::size_t begin, std::size_t end) const {
  std::vector<io::SampleStatus> out(end - begin, io::SampleStatus::kPending);
  for (std::size_t k = begin; k < end; ++k)
    if (by_index_[k]) out[k - begin] = by_index_[k]->status;
  return out;
}

std::vector<double> MemoryRowSource::column(const std::string& name, std::size_t begin, std::size_t end) const {
  const std::size_t off = schema_.offset(name), w = schema_.column(name).width;
  const std::vector<double> blank = schema_.blank_values();
  std::vector<double> out;
  out.reserve((end - begin) * w);
  for (std::size_t k = begin; k < end; ++k) {
    const std::vector<double>& v = by_index_[k] ? by_index_[k]->values : blank;
    out.insert(out.end(), v.begin() + static_cast<long>(off), v.begin() + static_cast<long>(off + w));
  }
  return out;
}

std::vector<io::SampleRow> MemoryRowSource::rows(std::size_t begin, std::size_t end) const {
  std::vector<io::SampleRow> out(end - begin);
  for (std::size_t k = begin; k < end; ++k) {
    io::SampleRow& r = out[k - begin];
    r.index = k;
    if (by_index_[k]) {
      r.status = by_index_[k]->status;
      r.values = by_index_[k]->values;
    } else {
      r.values = schema_.blank_values();
    }
  }
  return out;
}

namespace {

std::vector<io::SampleStatus> as_statuses(const std::vector<std::int8_t>& s) {
  std::vector<io::SampleStatus> out(s.size());
  std::transform(s.begin(), s.end(), out.begin(), [](std::int8_t v) { return static_cast<io::SampleStatus>(v); });
  return out;
}

std::vector<io::SampleRow> as_rows(std::size_t begin, std::size_t end, const std::vector<io::SampleStatus>& st,
                                   const std::vector<double>& v, std::size_t w) {
  std::vector<io::SampleRow> out(end - begin);
  for (std::size_t k = begin; k < end; ++k) {
    io::SampleRow& r = out[k - begin];
    r.index = k;
    r.status = st[k - begin];
    r.values.assign(v.begin() + static_cast<long>((k - begin) * w), v.begin() + static_cast<long>((k - begin + 1) * w));
  }
  return out;
}

}  // namespace

std::vector<io::SampleStatus> FileRowSource::statuses(std::size_t begin, std::size_t end) const {
  return as_statuses(reader_.statuses(begin, end));
}

std::vector<double> FileRowSource::column(const std::string& name, std::size_t begin, std::size_t end) const {
  return reader_.column(name, begin, end);
}

std::vector<io::SampleRow> FileRowSource::rows(std::size_t begin, std::size_t end) const {
  return as_rows(begin, end, statuses(begin, end), reader_.values(begin, end), schema_.row_width());
}

std::vector<io::SampleStatus> StoredRowSource::statuses(std::size_t begin, std::size_t end) const {
  return as_statuses(writer_.read_statuses(begin, end));
}

std::vector<double> StoredRowSource::column(const std::string& name, std::size_t begin, std::size_t end) const {
  return writer_.read_column(name, begin, end);
}

std::vector<io::SampleRow> StoredRowSource::rows(std::size_t begin, std::size_t end) const {
  return as_rows(begin, end, statuses(begin, end), writer_.read_values(begin, end), schema_.row_width());
}

}  // namespace perilune::campaigns
