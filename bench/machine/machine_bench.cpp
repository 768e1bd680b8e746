#include "bench/machine/machine_bench.hpp"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <ostream>
#include <string>

#include "bench/machine/measure.hpp"
#include "bench/machine/sections.hpp"
#include "campaigns/campaign_runner.hpp"
#include "io/gravity_readers.hpp"
#include "io/write_error.hpp"

namespace perilune::machine_bench {

namespace fs = std::filesystem;

int run_machine_bench(bool quick, const std::string& json_path, const io::DataPath& data, std::ostream& out) {
  const models::GravityField field = io::load_gravity_model("LP165P", data);
  out << "machine: " << cpu_model() << ", " << campaigns::available_cpus() << " CPU(s) usable\n\n";
  nlohmann::json j = {{"machine", {{"cpu", cpu_model()}}}, {"quick", quick}};
  const double ns_165 = gravity_section(field, quick, out, j);
  kernel_peak_section(field, ns_165, quick, out, j);
  std::string dirname = "perilune-bench-";
  dirname += std::to_string(getpid());
  const fs::path dir = fs::temp_directory_path() / dirname;
  fs::create_directories(dir);
  propagation_section(quick, data, out, j);
  maintained_section(quick, data, out, j);
  campaign_section(quick, data, dir, out, j);
  executables_section(quick, dir, out, j);
  fs::remove_all(dir);
  if (!json_path.empty()) {
    io::write_text_file(json_path, j.dump(2) + "\n");
    out << "wrote " << json_path << "\n";
  }
  return 0;
}

}  // namespace perilune::machine_bench
