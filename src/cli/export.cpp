#include <iostream>

#include "cli/commands.hpp"
#include "export/controller_export.hpp"
#include "io/output_file.hpp"
#include "io/scenario.hpp"

namespace ofc::cli {

void add_export(CLI::App& app, ExportOptions& opt) {
  auto* sub =
      app.add_subcommand("export", "Write the scenario's sampled-data controller as C99 for a target (docs/reference/export.md)");
  sub->add_option("scenario", opt.scenario, "Scenario JSON file")->required();
  sub->add_option("--out", opt.out, "Folder for <prefix>controller.h and <prefix>controller.c (created if missing)")->required();
  sub->add_option("--precision", opt.precision, "Arithmetic of the generated code: double or float")
      ->check(CLI::IsMember({"double", "float"}));
  sub->add_option("--prefix", opt.prefix, "Prefix of every public C name (macros in upper case)");
  sub->add_flag("-q,--quiet", opt.quiet, "Print nothing but errors");
}

int run_export(const ExportOptions& opt) {
  const scenario::Scenario sc = io::load_scenario(opt.scenario);
  for (const auto& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  const scenario::Problem problem = scenario::build_problem(sc);
  const scenario::Instance instance = scenario::build_instance(sc, problem);
  exporter::ExportOptions eo;
  eo.precision = opt.precision == "float" ? exporter::Precision::float_precision : exporter::Precision::double_precision;
  eo.prefix = opt.prefix;
  const exporter::ExportedCode code = exporter::export_controller(sc, problem, instance, eo);
  const std::string dir = opt.out.empty() || opt.out.back() == '/' ? opt.out : opt.out + "/";
  const std::string header = dir + code.header_name, source = dir + code.source_name;
  io::check_writable(header);
  io::check_writable(source);
  io::write_atomically(header, [&](std::ostream& os) { os << code.header; });
  io::write_atomically(source, [&](std::ostream& os) { os << code.source; });
  if (!opt.quiet) std::cout << sc.name << ": " << header << ", " << source << " (" << opt.precision << ")\n";
  return 0;
}

}  // namespace ofc::cli
