#include "calibrate/sweep_collect.hpp"

#include <iterator>

#include <nlohmann/json.hpp>

#include "calibrate/sweep_json.hpp"
#include "calibrate/sweep_plot.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/csv.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/report/html_page.hpp"

namespace sfrida::app {
namespace {


std::vector<double> heldout_of(const SweepScores& s) {
  return {s.iou_before, s.iou_after, s.soft_iou_before, s.soft_iou_after, s.ssim_before, s.ssim_after};
}

nlohmann::json job_json(const SweepFolder& f, const SweepJob& job, const JobRecord& r) {
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t a = 0; a < f.grid.axes.size(); ++a)
    values[f.grid.axes[a].field] = detail::sweep_value_to_json(job.values[a]);
  nlohmann::json j{{"job", job.name},       {"values", values},         {"status", std::string(to_word(r.status))},
                   {"exit_code", r.exit_code}, {"seconds", r.seconds},  {"slurm_job", r.slurm_job},
                   {"error", r.error}};
  if (r.status == JobStatus::done) {
    const auto& s = r.scores;
    j["heldout"] = {{"iou_before", s.iou_before},           {"iou_after", s.iou_after},
                    {"soft_iou_before", s.soft_iou_before}, {"soft_iou_after", s.soft_iou_after},
                    {"ssim_before", s.ssim_before},         {"ssim_after", s.ssim_after}};
    nlohmann::json model = nlohmann::json::object();
    for (const auto& [name, value] : s.model_after) model[name] = value;
    j["model_after"] = model;
  }
  return j;
}

}  // namespace

SweepTally tally_sweep(const std::vector<JobRecord>& records) {
  SweepTally t;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& r = records[k];
    if (r.status == JobStatus::done) {
      ++t.done;
      if (!t.best || r.scores.soft_iou_after > records[*t.best].scores.soft_iou_after) t.best = k;
    } else if (r.status == JobStatus::failed) {
      ++t.failed;
    } else {
      ++t.pending;
    }
  }
  return t;
}

std::string describe_job(const SweepFolder& folder, const SweepJob& job) {
  std::string s = job.name + " (";
  for (std::size_t a = 0; a < folder.grid.axes.size(); ++a)
    s += (a ? ", " : "") + folder.grid.axes[a].field + " = " + job.values[a].text();
  return s + ")";
}

std::string sweep_csv(const SweepFolder& folder, const std::vector<JobRecord>& records) {
  std::vector<std::string> header{"job"};
  for (const auto& a : folder.grid.axes) header.push_back(a.field);
  for (const char* h : {"status", "exit_code", "seconds", "slurm_job", "heldout_iou_before", "heldout_iou_after",
                        "heldout_soft_iou_before", "heldout_soft_iou_after", "heldout_ssim_before",
                        "heldout_ssim_after"})
    header.emplace_back(h);
  for (const char* f : kSweepModelFields) header.emplace_back(f);
  header.emplace_back("error");
  CsvWriter csv(header);
  for (std::size_t k = 0; k < folder.jobs.size(); ++k) {
    const auto& job = folder.jobs[k];
    const auto& r = records[k];
    std::vector<std::string> cells{job.name};
    for (const auto& v : job.values) cells.push_back(v.is_number() ? v.text() : CsvWriter::quoted(v.text()));
    cells.emplace_back(to_word(r.status));
    cells.push_back(std::to_string(r.exit_code));
    cells.push_back(format_number(r.seconds));
    cells.push_back(r.slurm_job);
    const bool done = r.status == JobStatus::done;
    for (double h : heldout_of(r.scores)) cells.push_back(done ? format_number(h) : "");
    for (std::size_t m = 0; m < kSweepModelFields.size(); ++m)
      cells.push_back(done ? format_number(r.scores.model_after.at(m).second) : "");
    cells.push_back(CsvWriter::quoted(r.error));
    csv.row(cells);
  }
  return csv.text();
}

namespace {

// report.html of a sweep: the heat map and one row per job, each naming the
// job's own report (docs/report.md).
void write_sweep_report(const SweepFolder& folder, const std::vector<JobRecord>& records) {
  report::HtmlPage page{"sfrida sweep", {}};
  page.sections.push_back(
      {"Held-out soft IoU over the grid", {report::Figure{"sweep_iou.png", "Held-out soft IoU after the fit, per job."}}});
  report::Table jobs;
  for (std::size_t k = 0; k < folder.jobs.size(); ++k) {
    const JobRecord& r = records[k];
    std::string line = describe_job(folder, folder.jobs[k]) + ": " + std::string(to_word(r.status));
    if (r.status == JobStatus::failed) line += " (exit " + std::to_string(r.exit_code) + "): " + r.error;
    if (r.status == JobStatus::done) line += "; report: " + folder.jobs[k].name + "/calibrate/report.html";
    jobs.rows.emplace_back(folder.jobs[k].name, line);
  }
  page.sections.push_back({"Jobs", {jobs}});
  page.sections.push_back({"Files", {report::Paragraph{"sweep.csv (one row per job), sweep.json, jobs.json, and each job's folder."}}});
  report::write_html_page(folder.dir / "report.html", page);
}

}  // namespace

SweepTally collect_sweep(const SweepFolder& folder, const std::vector<JobRecord>& records,
                         const nlohmann::json& provenance) {
  const SweepTally t = tally_sweep(records);
  nlohmann::json jobs = nlohmann::json::array();
  for (std::size_t k = 0; k < folder.jobs.size(); ++k) jobs.push_back(job_json(folder, folder.jobs[k], records[k]));
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : folder.grid.axes) axes.push_back(a.field);
  nlohmann::json out{{"format", "sfrida.sweep_result"},
                     {"version", 2},
                     {"axes", axes},
                     {"counts", {{"jobs", folder.jobs.size()}, {"done", t.done}, {"failed", t.failed},
                                 {"pending", t.pending}}},
                     {"best", nullptr},
                     {"jobs", jobs}};
  if (t.best) {
    const auto& b = jobs[*t.best];
    out["best"] = {{"job", b.at("job")},
                   {"values", b.at("values")},
                   {"criterion", "highest held-out mean soft IoU after calibration"},
                   {"heldout_soft_iou_after", records[*t.best].scores.soft_iou_after}};
  }
  if (!provenance.is_null()) out["provenance"] = provenance;
  write_file_atomic(folder.dir / "sweep.csv", sweep_csv(folder, records));
  write_png(folder.dir / "sweep_iou.png", plot_sweep(folder, records));
  write_json_atomic(folder.dir / "sweep.json", out);
  write_sweep_report(folder, records);
  return t;
}

}  // namespace sfrida::app
