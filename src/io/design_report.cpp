#include "io/design_report.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/certificate_json.hpp"
#include "io/csv_stream.hpp"
#include "io/loop_json.hpp"
#include "io/number_text.hpp"
#include "io/output_file.hpp"

namespace ofc::io {

namespace {

std::string num(double x) { return io::significant(x, 4); }

std::string opt_num(const std::optional<double>& x, const std::string& unit = "") {
  return x ? num(*x) + unit : std::string("none");
}

const char* block_name(stability::CoordinateBound::Block b) {
  switch (b) {
    case stability::CoordinateBound::Block::position:
      return "position x~_d";
    case stability::CoordinateBound::Block::attitude:
      return "attitude eps~_d";
    case stability::CoordinateBound::Block::estimate:
      return "estimate e_e";
  }
  return "?";
}

}  // namespace

std::vector<std::string> verification_files() {
  return {"loop.json",       "certificate.json", "export/ofc_controller.h", "export/ofc_controller.c", "export/trace.csv",
          "export/replay.c", "report.md"};
}

void write_verification_files(const std::string& dir, const std::string& name, const design::Verification& v,
                              const std::string& version) {
  // A file this verification does not write is removed (std::filesystem::remove: nothing if
  // absent), so that DIR never holds an earlier design's margins, certificate or controller beside
  // this design's report, which says "none" for them.
  auto drop = [&](const char* file) { std::filesystem::remove(dir + file); };
  if (v.loop) write_loop_json(dir + "loop.json", name, *v.loop, version);
  else
    drop("loop.json");
  if (v.certificate) write_certificate_json(dir + "certificate.json", name, *v.certificate, v.omega, version);
  else
    drop("certificate.json");
  if (v.code) {
    write_atomically(dir + "export/" + v.code->header_name, [&](std::ostream& o) { o << v.code->header; });
    write_atomically(dir + "export/" + v.code->source_name, [&](std::ostream& o) { o << v.code->source; });
    write_atomically(dir + "export/replay.c", [&](std::ostream& o) { o << design::replay_harness(); });
    CsvStreamWriter trace(dir + "export/trace.csv", v.trace_columns);
    const std::size_t w = v.trace_columns.size();
    for (std::size_t k = 0; k + w <= v.trace.size(); k += w) trace.row(v.trace.data() + k, w);
    trace.commit();
  } else {
    for (const char* file : {"export/ofc_controller.h", "export/ofc_controller.c", "export/trace.csv", "export/replay.c"})
      drop(file);
  }
}

void write_design_report(const std::string& path, const design::Evaluator& ev, const design::Verification& v,
                         const DesignReport& r) {
  const design::DesignSpec& spec = ev.spec();
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  write_atomically(path, [&](std::ostream& o) {
    o << "# " << r.title << "\n\n"
      << "Verdicts from the verification (" << spec.verify_seeds.size() << " verify seeds x " << ev.corners().size()
      << " model corner(s), integrator tolerances x0.1), not from the search.\n\n"
      << "| requirement | kind | value | bound | margin | method | verdict |\n|---|---|---|---|---|---|---|\n";
    for (const auto& row : r.rows)
      o << "| " << cell(row.requirement) << " | " << row.kind << " | " << row.value << " | " << row.bound << " | " << row.margin
        << " | " << cell(row.method) << " | **" << row.verdict << "** |\n";
    for (const auto& n : r.notes) o << "\n- " << n;
    o << "\n\n## Design\n\n"
      << r.candidates << " candidates (" << r.stop_reason
      << "); the designed scenario is design.json.\n\n| parameter | designed | base | range |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i < spec.parameters.size(); ++i)
      o << "| " << spec.parameters[i].path << " | " << num(r.p[i]) << " | " << num(spec.base_values[i]) << " | ["
        << num(spec.parameters[i].min) << ", " << num(spec.parameters[i].max) << "] |\n";
    o << "\n## Verification runs\n\n" << v.result.runs.size() << " runs, " << v.result.failed << " failed (verify.csv).\n";

    o << "\n## Loop margins (`ofc loop design.json`, loop.json)\n\nOf the designed scenario (the nominal model; a requirement "
         "reads the "
         "worst model corner).\n\n";
    if (!v.loop) {
      o << "none: " << v.loop_error << "\n";
    } else if (!v.loop->stable) {
      o << "closed loop spectral radius " << num(v.loop->spectral_radius) << ": " << v.loop->unstable_reason << "\n";
    } else {
      const auto& a = *v.loop;
      o << "Linearised about the end of the motion, broken at the plant input; spectral radius " << num(a.spectral_radius)
        << ".\n\n| channel | gain margin low | gain margin high | phase margin [deg] | delay margin [s] | disk alpha "
           "|\n|---|---|---|---|---|---|\n";
      for (std::size_t i = 0; i < a.per_channel.size(); ++i) {
        const auto& c = a.per_channel[i];
        o << "| " << i + 1 << " | " << opt_num(c.gain_low.value) << " | " << opt_num(c.gain_high.value) << " | "
          << opt_num(c.phase.value) << " | " << opt_num(c.delay.value) << " | " << num(c.disk_alpha) << " |\n";
      }
      if (a.all)
        o << "\nAll channels at once: disk margin alpha in [" << num(a.all->alpha_lower) << ", " << num(a.all->alpha_upper)
          << "] (lower: guaranteed by mu's D-scaling bound).";
      o << " Exact delay margin: " << (a.delay_exact.extra ? num(*a.delay_exact.extra) + " s" : "none: " + a.delay_exact.reason)
        << ".\n";
    }

    o << "\n## Certificate (`ofc certify design.json`, certificate.json)\n\nOf the designed scenario (the nominal model).\n\n";
    if (!v.certificate) {
      o << "none: " << v.certificate_error << "\n";
    } else {
      const auto& c = *v.certificate;
      o << "At rest after t = " << num(c.rest_time) << " s: spectral radius " << num(c.model.spectral_radius)
        << " at the noise-free fixed point; error box K = " << num(c.noise_sigmas) << " sigma plus half the quantiser's step.\n\n"
        << "| block | largest l1 ultimate bound | largest ellipsoid bound |\n|---|---|---|\n";
      for (auto b : {stability::CoordinateBound::Block::position, stability::CoordinateBound::Block::attitude,
                     stability::CoordinateBound::Block::estimate}) {
        double l1 = -1, el = -1;
        for (const auto& x : c.bounds)
          if (x.block == b) l1 = std::max(l1, x.l1.bound), el = std::max(el, x.ellipsoid);
        if (l1 >= 0) o << "| " << block_name(b) << " | " << num(l1) << " | " << num(el) << " |\n";
      }
      if (c.region)
        o << "\nRegion: "
          << (c.region->exists
                  ? "{V <= " + num(c.region->level) + "}, radius " + num(c.region->radius) + " in zeta (sampled evidence)"
                  : "none certified: " + c.region->reason)
          << ".";
      if (c.saturation_outside) o << " Not certified: the actuator's limit (a saturated loop is not the map certified).";
      o << "\n";
    }

    o << "\n## Export and SIL replay (export/)\n\n";
    if (!v.code) {
      o << "no export: " << v.export_error << "\n";
    } else {
      o << "`ofc export design.json` (double): export/" << v.code->header_name << ", export/" << v.code->source_name
        << ". The trace of ofc's own run on verify seed " << v.trace_seed << " (" << v.trace_status << "): export/trace.csv, "
        << v.trace.size() / std::max<std::size_t>(1, v.trace_columns.size()) << " samples.\n\n"
        << "Replay (export/replay.c with the exported C; every command within 1e-12 relative + " << r.replay.abs_tolerance
        << "): " << (v.code && r.replay.ran ? (r.replay.passed ? "**PASS**, " : "**FAIL**, ") : std::string()) << r.replay.summary
        << "\n";
    }
  });
}

}  // namespace ofc::io
