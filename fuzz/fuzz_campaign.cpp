// libFuzzer harness: the campaign-file parser. Any input must either parse into a campaign
// whose samples, schema and costs can be formed, or raise one CampaignError; anything else
// (another exception, a crash, a sanitizer report, runaway memory) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/mission_kind.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const perilune::campaigns::Campaign c = perilune::kinds::parse_campaign(text, "fuzz.toml");
    const auto schema = c.kind->schema(c);
    const std::size_t n = c.sample_count();
    for (std::size_t k : {std::size_t{0}, n / 2, n - 1}) {
      const auto s = c.sample(k);
      (void)c.kind->relative_cost(c, s);
      (void)c.kind->core_seconds(c, s);
      (void)c.grid_index(k);
    }
    (void)c.trajectory_length();
    (void)schema.row_width();
  } catch (const perilune::campaigns::CampaignError&) {
  }
  return 0;
}
