#pragma once
// The final rows of a campaign, read in blocks of samples, so that statistics, sensitivity
// indices and grid refinement never need every row in memory at once (10^7-sample campaigns).
// Two sources: the rows of a results file being written (run_campaign reads back what the
// writer stored, after a checkpoint) and rows already in memory (merge, tests), which give
// the same numbers bit for bit.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/result_schema.hpp"
#include "io/results_file.hpp"
#include "io/sample_row.hpp"

namespace perilune::campaigns {

class RowSource {
 public:
  virtual ~RowSource() = default;
  // Per sample of [begin, end): the status (pending when the sample has no final row).
  virtual std::vector<io::SampleStatus> statuses(std::size_t begin, std::size_t end) const = 0;
  // One result column's values over [begin, end), [sample][width].
  virtual std::vector<double> column(const std::string& name, std::size_t begin, std::size_t end) const = 0;
  // Rows [begin, end) with index, status and values (no strings, no trajectories).
  virtual std::vector<io::SampleRow> rows(std::size_t begin, std::size_t end) const = 0;
};

// Rows in memory, by index (a row's absence reads as pending with blank values).
class MemoryRowSource final : public RowSource {
 public:
  MemoryRowSource(const std::vector<io::SampleRow>& rows, std::size_t n_samples, const io::ResultSchema& schema);
  std::vector<io::SampleStatus> statuses(std::size_t begin, std::size_t end) const override;
  std::vector<double> column(const std::string& name, std::size_t begin, std::size_t end) const override;
  std::vector<io::SampleRow> rows(std::size_t begin, std::size_t end) const override;

 private:
  std::vector<const io::SampleRow*> by_index_;
  const io::ResultSchema& schema_;
};

// The rows a ResultsWriter has stored (call after its checkpoint()).
class StoredRowSource final : public RowSource {
 public:
  StoredRowSource(io::ResultsWriter& writer, const io::ResultSchema& schema) : writer_(writer), schema_(schema) {}
  std::vector<io::SampleStatus> statuses(std::size_t begin, std::size_t end) const override;
  std::vector<double> column(const std::string& name, std::size_t begin, std::size_t end) const override;
  std::vector<io::SampleRow> rows(std::size_t begin, std::size_t end) const override;

 private:
  io::ResultsWriter& writer_;
  const io::ResultSchema& schema_;
};

// The rows of a finished (or live) results file (perilune summary).
class FileRowSource final : public RowSource {
 public:
  FileRowSource(const io::ResultsReader& reader, const io::ResultSchema& schema) : reader_(reader), schema_(schema) {}
  std::vector<io::SampleStatus> statuses(std::size_t begin, std::size_t end) const override;
  std::vector<double> column(const std::string& name, std::size_t begin, std::size_t end) const override;
  std::vector<io::SampleRow> rows(std::size_t begin, std::size_t end) const override;

 private:
  const io::ResultsReader& reader_;
  const io::ResultSchema& schema_;
};

// How many samples a block read holds at most (about 0.5 MB per column of doubles).
constexpr std::size_t kRowBlock = 65536;

}  // namespace perilune::campaigns
