// Rows as bytes for the MPI workers (io/sample_row_codec.hpp): a round trip keeps every bit,
// NaNs and strings included; a cut or corrupted message is refused, never read past its end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/sample_row_codec.hpp"

using namespace perilune;

TEST(SampleRowCodec, RoundTripIsBitExact) {
  std::vector<io::SampleRow> rows(3);
  rows[0].index = 7;
  rows[0].status = io::SampleStatus::kImpact;
  rows[0].stop_event = "impact";
  rows[0].wall_seconds = 0.125;
  rows[0].values = {1.0 / 3.0, std::numeric_limits<double>::quiet_NaN(), -0.0, 1e300};
  rows[0].trajectory = {{1.5f, std::nanf("")}, {}, {3.25f}};
  rows[1].index = 123456789012ULL;
  rows[1].status = io::SampleStatus::kFailed;
  rows[1].message = "step limit reached (20 steps) at t = 3.78";
  rows[2].status = io::SampleStatus::kPending;
  const std::vector<char> bytes = io::encode_rows(rows);
  const std::vector<io::SampleRow> back = io::decode_rows(bytes);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].index, rows[k].index);
    EXPECT_EQ(back[k].status, rows[k].status);
    EXPECT_EQ(back[k].stop_event, rows[k].stop_event);
    EXPECT_EQ(back[k].message, rows[k].message);
    EXPECT_EQ(std::memcmp(&back[k].wall_seconds, &rows[k].wall_seconds, sizeof(double)), 0);
    ASSERT_EQ(back[k].values.size(), rows[k].values.size());
    if (!rows[k].values.empty()) {
      EXPECT_EQ(std::memcmp(back[k].values.data(), rows[k].values.data(), rows[k].values.size() * sizeof(double)), 0);
    }
    ASSERT_EQ(back[k].trajectory.size(), rows[k].trajectory.size());
    for (std::size_t v = 0; v < rows[k].trajectory.size(); ++v) {
      ASSERT_EQ(back[k].trajectory[v].size(), rows[k].trajectory[v].size());
      if (!rows[k].trajectory[v].empty()) {
        EXPECT_EQ(std::memcmp(back[k].trajectory[v].data(), rows[k].trajectory[v].data(), rows[k].trajectory[v].size() * sizeof(float)), 0);
      }
    }
  }
}

TEST(SampleRowCodec, TruncatedOrCorruptMessagesAreRefused) {
  std::vector<io::SampleRow> rows(1);
  rows[0].values = {1.0, 2.0};
  rows[0].trajectory = {{1.0f, 2.0f}};
  std::vector<char> bytes = io::encode_rows(rows);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_THROW(io::decode_rows(std::span<const char>(bytes.data(), cut)), std::runtime_error) << cut;
  bytes.push_back(0);
  EXPECT_THROW(io::decode_rows(bytes), std::runtime_error);  // trailing bytes
  bytes.pop_back();
  bytes[4 + 8] = 9;  // the status byte of the first row
  EXPECT_THROW(io::decode_rows(bytes), std::runtime_error);
}
