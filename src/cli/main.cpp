/// ofc: output-feedback tracking control of mechanical systems on R^n x SO(3)^l.
#include <iostream>

#include "cli/commands.hpp"
#include "cli/version.hpp"
#include "io/input_error.hpp"
#include "io/output_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ofc: output-feedback tracking control of mechanical systems on R^n x SO(3)^l"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ofc " + ofc::version_string(), "Print the version (and the git revision it was built from) and exit");
  ofc::cli::SimulateOptions simulate;
  ofc::cli::add_simulate(app, simulate);
  ofc::cli::CheckOptions check;
  ofc::cli::add_check(app, check);
  ofc::cli::SweepOptions sweep;
  ofc::cli::add_sweep(app, sweep);
  ofc::cli::MergeOptions merge;
  ofc::cli::add_merge(app, merge);
  ofc::cli::TuneOptions tune;
  ofc::cli::add_tune(app, tune);
  ofc::cli::RegionOptions region;
  ofc::cli::add_region(app, region);
  ofc::cli::MarginsOptions margins;
  ofc::cli::add_margins(app, margins);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("simulate")) return ofc::cli::run_simulate(simulate);
    if (app.got_subcommand("check")) return ofc::cli::run_check(check);
    if (app.got_subcommand("sweep")) return ofc::cli::run_sweep(sweep);
    if (app.got_subcommand("merge")) return ofc::cli::run_merge(merge);
    if (app.got_subcommand("tune")) return ofc::cli::run_tune(tune);
    if (app.got_subcommand("region")) return ofc::cli::run_region(region);
    if (app.got_subcommand("margins")) return ofc::cli::run_margins(margins);
  } catch (const ofc::io::InputError& e) {
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 2;
  } catch (const ofc::io::OutputError& e) {  // a result file named on the command line cannot be written
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
