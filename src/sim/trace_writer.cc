#include "sim/trace_writer.h"

namespace stonewalk {

std::vector<std::string> TraceColumns(int nq, int nv, int nu) {
  std::vector<std::string> columns = {"t", "domain", "stance", "tau"};
  for (int i = 0; i < nq; ++i) columns.push_back("qpos" + std::to_string(i));
  for (int i = 0; i < nv; ++i) columns.push_back("qvel" + std::to_string(i));
  for (int i = 0; i < nu; ++i) columns.push_back("ctrl" + std::to_string(i));
  for (const char* name : {"h1", "h2", "h3", "h4", "B1", "B2", "B3", "B4", "V", "delta",
                           "delta_gamma", "qp_status", "qp_us"}) {
    columns.emplace_back(name);
  }
  return columns;
}

TraceWriter::TraceWriter(const std::string& trace_path, const std::string& timing_path,
                         const mjModel* m)
    : m_(m),
      csv_(trace_path, TraceColumns(m->nq, m->nv, m->nu)),
      timing_(timing_path, {"t", "qp_status", "qp_us", "tick_us"}) {}

void TraceWriter::Write(const mjData* d, const StepContext& context, const TickRecord& record) {
  csv_.field(d->time);
  csv_.field(ToString(context.domain));
  csv_.field(ToString(context.stance));
  csv_.field(record.tau);
  for (int i = 0; i < m_->nq; ++i) csv_.field(d->qpos[i]);
  for (int i = 0; i < m_->nv; ++i) csv_.field(d->qvel[i]);
  for (int i = 0; i < m_->nu; ++i) csv_.field(d->ctrl[i]);
  for (double h : record.h) csv_.field(h);
  for (double b : record.B) csv_.field(b);
  csv_.field(record.V);
  csv_.field(record.delta);
  csv_.field(record.delta_gamma);
  csv_.field(record.qp_status);
  csv_.field(kNotApplicable);  // measured times go to timing.csv (see the header)
  csv_.end_row();
  timing_.field(d->time);
  timing_.field(record.qp_status);
  timing_.field(record.qp_us);
  timing_.field(record.tick_us);
  timing_.end_row();
}

const std::vector<std::string>& StepColumns() {
  static const std::vector<std::string> columns = {
      "step",         "foot",         "t",      "target_length",    "target_width", "length",
      "width",        "length_error", "width_error", "within_tolerance", "on_stone"};
  return columns;
}

void WriteSteps(const std::string& path, const std::vector<TouchdownRow>& rows) {
  CsvWriter csv(path, StepColumns());
  for (const TouchdownRow& r : rows) {
    csv.field(r.step);
    csv.field(ToString(r.foot));
    csv.field(r.t);
    csv.field(r.target_length);
    csv.field(r.target_width);
    csv.field(r.length);
    csv.field(r.width);
    csv.field(r.length_error);
    csv.field(r.width_error);
    csv.field(r.within_tolerance ? 1.0 : 0.0);
    csv.field(r.on_stone ? 1.0 : 0.0);
    csv.end_row();
  }
  csv.close();
}

}  // namespace stonewalk
