#include "api/tune_stages.hpp"

#include <sstream>

#include "io/output_file.hpp"

namespace ofc::api {

TuneStages tune_stages(const io::TuneFile& file, const tuning::Objective& J, int jobs, const std::atomic<bool>* stop,
                       const std::function<void(std::size_t, const tuning::Evaluation&, bool)>& on_evaluation,
                       const std::function<void(const tuning::TuneResult&)>& on_search_end) {
  const tuning::TuneSpec& spec = file.spec;
  TuneStages out;
  std::size_t offset = 0;
  tuning::TunerOptions topt;
  topt.stop = stop;
  topt.on_evaluation = [&](std::size_t k, const tuning::Evaluation& e, bool improved) {
    if (on_evaluation) on_evaluation(offset + k, e, improved);
  };
  out.search = tuning::tune(J, topt);
  if (on_search_end) on_search_end(out.search);
  // Two stages: polish on simulation from the predicted search's best point (its start).
  if (spec.fidelity == tuning::Fidelity::two_stage && out.search.best && !out.search.interrupted) {
    out.polish_spec = spec;
    for (std::size_t i = 0; i < spec.parameters.size(); ++i)
      out.polish_spec->parameters[i].start = out.search.evaluations[*out.search.best].p[i];
    const tuning::Objective polish(*out.polish_spec, jobs, false);
    offset = out.search.evaluations.size();
    out.polish = tuning::tune(polish, topt);
  }
  return out;
}

std::string tuned_description(const tuning::TuneSpec& spec, const tuning::Evaluation& best, const tuning::TuneResult& r,
                              const std::string& version) {
  std::ostringstream d;
  d << "ofc tune " << spec.file << ": " << spec.algorithm << (spec.local_algorithm.empty() ? "" : " + " + spec.local_algorithm)
    << ", best feasible of " << r.evaluations.size() << " evaluations, J = " << io::format_double(best.J) << " on "
    << spec.seeds.size() << " search seeds (ofc " << version << ")";
  return d.str();
}

}  // namespace ofc::api
