// perilune validate CAMPAIGN [--data-dir D]: parse and check a campaign; print the sample
// count and the cost estimate.
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "campaigns/run_pipeline.hpp"
#include "kinds/registry.hpp"

namespace perilune::apps {

Subcommand add_validate_command(CLI::App& app, const CommandContext& ctx) {
  struct Args {
    std::string campaign, data_dir;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("validate", "parse and check a campaign; print sample count and cost estimate");
  cmd->add_option("campaign", a->campaign, "campaign file (TOML)")->required();
  add_data_dir_option(cmd, a->data_dir);
  return {cmd, [a, ctx] {
            report_setup_on_stderr("auto", ctx);
            return campaigns::validate_campaign(a->campaign, kinds::registry(), data_path(a->data_dir), std::cout);
          }};
}

}  // namespace perilune::apps
