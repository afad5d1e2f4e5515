#include "design/verification.hpp"

#include <stdexcept>

#include "scenario/assembly.hpp"
#include "scenario/input_error.hpp"
#include "stability/analysis.hpp"

namespace ofc::design {

namespace {

/// Every control sample's t, y and command, kept in memory (the trace file is written by io/).
class TraceRows : public simulation::SampleSink {
 public:
  explicit TraceRows(std::vector<double>& rows) : rows_(rows) {}
  void sample(double t, const double* y, int ny, const double* c, int nc) override {
    rows_.push_back(t);
    rows_.insert(rows_.end(), y, y + ny);
    rows_.insert(rows_.end(), c, c + nc);
  }

 private:
  std::vector<double>& rows_;
};

}  // namespace

Verification verify(const Evaluator& evaluator, const std::vector<double>& p, int jobs) {
  const DesignSpec& spec = evaluator.spec();
  Verification v;
  EvaluationOptions vo;
  vo.jobs = jobs;
  vo.tolerance_factor = 0.1;
  v.result = evaluator.evaluate(p, spec.verify_seeds, vo);
  v.scenario = evaluator.corner_with(0, p);
  v.scenario.name = spec.name;  // as design.json names it

  try {  // `ofc loop SCENARIO` (its defaults)
    v.loop = stability::analyse_loop(v.scenario);
  } catch (const std::exception& e) {
    v.loop_error = e.what();
  }
  try {  // `ofc certify SCENARIO` (its defaults: K = 4, the nonlinear region too)
    v.certificate = stability::certify(v.scenario);
    if (v.scenario.output_feedback()) {
      const stability::Analysis a = stability::analyse(v.scenario, {std::nullopt, false, false});
      if (a.rho_max.exists) v.omega = a.region.radius;
    }
  } catch (const std::exception& e) {
    v.certificate_error = e.what();
  }

  try {  // `ofc export SCENARIO` and the trace of `ofc simulate SCENARIO --trace` on the first verify seed
    const scenario::Problem problem = scenario::build_problem(v.scenario);
    scenario::Instance instance = scenario::build_instance(v.scenario, problem);
    v.code = exporter::export_controller(v.scenario, problem, instance, exporter::ExportOptions{});
    v.trace_seed = spec.verify_seeds.front();
    instance.seed = v.trace_seed;
    instance.options.keep_rows = false;
    v.trace_columns = {"t"};
    for (int j = 1; j <= problem.plant->coordinate_count(); ++j) v.trace_columns.push_back("y_" + std::to_string(j));
    for (int j = 1; j <= problem.plant->actuator_count(); ++j) v.trace_columns.push_back("u_" + std::to_string(j));
    scenario::Setup st = scenario::make_setup(problem, instance);
    simulation::ClosedLoop loop = st.loop();
    TraceRows rows(v.trace);
    loop.trace = &rows;
    const simulation::RunResult r = simulation::run(loop, st.options);
    v.trace_status = r.status;
  } catch (const std::exception& e) {
    v.export_error = e.what();
    v.code.reset();
  }
  return v;
}

}  // namespace ofc::design
