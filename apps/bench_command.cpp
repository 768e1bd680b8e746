#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "bench/machine/machine_bench.hpp"

namespace perilune::apps {

Subcommand add_bench_command(CLI::App& app, const CommandContext&) {
  struct Args {
    bool quick = false;
    std::string json, data_dir;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "measure this machine's throughput (gravity vs GeographicLib, days per core-second, parallel efficiency)");
  cmd->add_flag("--quick", a->quick, "a short run (about a minute)");
  cmd->add_option("--json", a->json, "also write the figures as JSON");
  add_data_dir_option(cmd, a->data_dir);
  return {cmd, [a] { return machine_bench::run_machine_bench(a->quick, a->json, data_path(a->data_dir), std::cout); }};
}

}  // namespace perilune::apps
