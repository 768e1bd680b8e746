// perilune summary FILE: a results file as a table (campaigns/results_summary.hpp).
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "campaigns/results_summary.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {

Subcommand add_summary_command(CLI::App& app, const CommandContext&) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("summary", "print a results file as a table");
  cmd->add_option("file", *file, "results file (HDF5)")->required()->check(CLI::ExistingFile);
  return {cmd, [file] {
            campaigns::print_summary(*file, kinds::campaign_of_file(io::read_root_attributes(*file), *file), std::cout);
            return 0;
          }};
}

}  // namespace perilune::apps
