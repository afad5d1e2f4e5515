/// ofc: output-feedback tracking control of mechanical systems on R^n x SO(3)^l.
#include <filesystem>
#include <iostream>
#include <new>
#include <string_view>

#include "cli/commands.hpp"
#include "cli/suggest.hpp"
#include "cli/version.hpp"
#include "io/input_error.hpp"
#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace {

/// The command's input file, for a message about a JSON value that escaped io/'s checks.
std::string input_file(const CLI::App& app, const ofc::cli::SimulateOptions& simulate, const ofc::cli::CheckOptions& check,
                       const ofc::cli::SweepOptions& sweep, const ofc::cli::TuneOptions& tune,
                       const ofc::cli::DesignOptions& design) {
  if (app.got_subcommand("simulate")) return simulate.scenario;
  if (app.got_subcommand("check")) return check.scenario;
  if (app.got_subcommand("sweep")) return sweep.sweep;
  if (app.got_subcommand("tune")) return tune.tune;
  if (app.got_subcommand("design")) return design.design;
  return "(input)";
}

/// A library message without its internal tag, e.g. the JSON library's "[json.exception.type_error.302] ".
std::string without_prefix(const std::string& what) {
  if (!what.empty() && what.front() == '[') {
    const std::size_t close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  // `ofc --version` alone answers before the command tree is built: building CLI11's tree of every
  // subcommand and option costs about as much as the rest of the process's start-up
  // (docs/studies/performance_limits.md, section 8). The output is the version flag's below.
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::cout << "ofc " << ofc::version_string() << "\n";
    return 0;
  }
  CLI::App app{"ofc: output-feedback tracking control of mechanical systems on R^n x SO(3)^l"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ofc " + ofc::version_string(),
                       "Print the version (and the git revision it was built from) and exit");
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
  ofc::cli::LoopOptions loop;
  ofc::cli::add_loop(app, loop);
  ofc::cli::ExportOptions export_options;
  ofc::cli::add_export(app, export_options);
  ofc::cli::CertifyOptions certify;
  ofc::cli::add_certify(app, certify);
  ofc::cli::DesignOptions design;
  ofc::cli::add_design(app, design);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);                  // --help
    if (const auto unknown = ofc::cli::unknown_name_message(app)) {  // a typo: name it, and the nearest known name
      std::cerr << "ofc: error: " << *unknown << "\n";
      return 2;
    }
    std::cerr << "ofc: error: command line: " << e.what() << " (ofc --help, ofc SUBCOMMAND --help)\n";
    return 2;
  }
  try {
    if (app.got_subcommand("simulate")) return ofc::cli::run_simulate(simulate);
    if (app.got_subcommand("check")) return ofc::cli::run_check(check);
    if (app.got_subcommand("sweep")) return ofc::cli::run_sweep(sweep);
    if (app.got_subcommand("merge")) return ofc::cli::run_merge(merge);
    if (app.got_subcommand("tune")) return ofc::cli::run_tune(tune);
    if (app.got_subcommand("region")) return ofc::cli::run_region(region);
    if (app.got_subcommand("margins")) return ofc::cli::run_margins(margins);
    if (app.got_subcommand("loop")) return ofc::cli::run_loop(loop);
    if (app.got_subcommand("export")) return ofc::cli::run_export(export_options);
    if (app.got_subcommand("certify")) return ofc::cli::run_certify(certify);
    if (app.got_subcommand("design")) return ofc::cli::run_design(design);
  } catch (const ofc::InputError& e) {
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 2;
  } catch (const ofc::io::OutputError& e) {  // a result file named on the command line cannot be written
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 2;
  } catch (const ofc::io::JsonError& e) {
    // Every file is parsed and read through io/ (InputError); a JSON exception here means a value
    // of an input document was used without its check: still the input's fault, said in ofc's words.
    std::cerr << "ofc: error: " << input_file(app, simulate, check, sweep, tune, design)
              << ": a value of an unexpected type or range (" << without_prefix(e.what()) << ")\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {  // a path that cannot be read or created
    std::cerr << "ofc: error: " << e.path1().string() << ": " << e.code().message() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "ofc: error: out of memory (the run could not allocate what it needs)\n";
    return 1;
  } catch (const CLI::Error& e) {
    std::cerr << "ofc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // a run that failed in a way no status describes
    std::cerr << "ofc: error: the run failed: " << without_prefix(e.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << "ofc: error: the run failed with an unknown exception\n";
    return 1;
  }
  return 2;
}
