#pragma once
// `perilune tune` as one library call: tune the liu2022 weights of a one-orbit campaign
// ([control] weights = "optimize"), print them, and write the campaign file with them.
//
// The written file is the user's text with two edits located by toml++ (the parser's source
// positions, not a string search): the value of control.weights replaced by the inline table
// { a = ..., e = ..., i = ... } (17 significant digits: the run reproduces the tuned weights
// to the bit), and the [tuning] section's lines removed. Comments, order and spacing stay as
// written.
#include <array>
#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "io/data_path.hpp"

namespace perilune::lunar {

// `text` with the weights in place of control.weights and no [tuning] section;
// CampaignError (naming `name_for_errors`) when the text has no control.weights.
std::string campaign_with_weights(const std::string& text, const std::string& name_for_errors, const std::array<double, 3>& weights);

struct TuneRequest {
  std::filesystem::path campaign, out;  // out empty: <campaign>-tuned.toml
  int threads = 0;                      // 0: every CPU
  io::DataPath data;
  const std::atomic<bool>* cancel = nullptr;
};
// Tunes, prints the weights and objective on `out`, writes the tuned campaign; returns 0.
int tune_campaign_file(const TuneRequest& r, std::ostream& out);

}  // namespace perilune::lunar
