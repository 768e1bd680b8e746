// perilune summary FILE [--event EXPR]...: a results file as a table (campaigns/results_summary.hpp),
// with the proportions of any events asked for. A file HDF5 cannot read (a failed checksum, a
// truncated block) or whose stored campaign does not parse is refused as damaged (exit 2).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "campaigns/results_summary.hpp"
#include "io/crash_probe.hpp"
#include "io/damaged_file.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {
namespace {

int summarize(const std::string& file, const std::vector<std::string>& events) {
  io::refuse_if_strings_crash(file);
  campaigns::Campaign c = kinds::campaign_of_file(io::read_root_attributes(file), file);
  const io::ResultSchema schema = c.kind->schema(c);
  for (const std::string& e : events) {
    try {
      c.events.push_back({e, campaigns::EventExpression(e, schema)});
    } catch (const campaigns::EventError& err) {
      throw campaigns::CampaignError("--event \"" + e + "\": " + err.what());
    }
  }
  campaigns::print_summary(file, c, std::cout);
  return 0;
}

}  // namespace

Subcommand add_summary_command(CLI::App& app, const CommandContext&) {
  struct Args {
    std::string file;
    std::vector<std::string> events;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("summary", "print a results file as a table");
  cmd->add_option("file", a->file, "results file (HDF5)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--event", a->events,
                  "also the proportion of the finished samples for which this expression holds, e.g. \"lifetime_days < 30\" "
                  "(repeatable; the language of [events], docs/campaigns.md)");
  return {cmd, [a] {
            try {
              return summarize(a->file, a->events);
            } catch (const io::DamagedFile&) {
              throw;
            } catch (const campaigns::CampaignError&) {
              throw;
            } catch (const std::runtime_error& e) {
              // A read HDF5 refused: the file is at fault, not the command.
              throw io::DamagedFile(a->file, std::string("a part of it cannot be read (") + e.what() + ")");
            }
          }};
}

}  // namespace perilune::apps
