// perilune summary FILE [--event EXPR]...: a results file as a table (campaigns/results_summary.hpp),
// with the proportions of any events asked for.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "campaigns/results_summary.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {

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
            campaigns::Campaign c = kinds::campaign_of_file(io::read_root_attributes(a->file), a->file);
            const io::ResultSchema schema = c.kind->schema(c);
            for (const std::string& e : a->events) {
              try {
                c.events.push_back({e, campaigns::EventExpression(e, schema)});
              } catch (const campaigns::EventError& err) {
                throw campaigns::CampaignError("--event \"" + e + "\": " + err.what());
              }
            }
            campaigns::print_summary(a->file, c, std::cout);
            return 0;
          }};
}

}  // namespace perilune::apps
