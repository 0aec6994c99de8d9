// The TAMP evaluation's report (tamp_evaluation.hpp): per problem and method, task success with its 95 %
// Wilson interval, how often each skeleton won, the symbolic and geometric planning times, and the targets of
// the evaluation (direct picks where the box is out of reach, TAMP against the correct skeleton given on the
// same scenes, out-of-distribution objects touched).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "stap_nn/file_io.hpp"
#include "tamp_evaluation.hpp"

namespace stap::apps {

namespace {

struct Group {
  std::string problem, method;
  std::vector<const TampRecord*> rows;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

std::string pct(int k, int n) {
  if (n == 0) return "–";
  const auto [lo, hi] = wilson_interval(k, n);
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%d/%d = %.0f %% [%.0f, %.0f]", k, n, 100.0 * k / n, 100 * lo, 100 * hi);
  return buf;
}

std::vector<Group> groups_of(const std::vector<TampRecord>& rows) {
  std::vector<Group> out;
  for (const TampRecord& r : rows) {
    auto g = std::find_if(out.begin(), out.end(), [&](const Group& x) { return x.problem == r.problem && x.method == r.method; });
    if (g == out.end()) g = out.insert(out.end(), Group{r.problem, r.method, {}});
    g->rows.push_back(&r);
  }
  const auto rank = [](const std::string& m) { return m == "greedy" ? 0 : m == "policy_cem" ? 1 : 2; };
  std::stable_sort(out.begin(), out.end(), [&](const Group& a, const Group& b) {
    return a.problem != b.problem ? a.problem < b.problem : rank(a.method) < rank(b.method);
  });
  return out;
}

}  // namespace

void write_tamp_report(const std::string& directory, const std::vector<TampRecord>& rows, const std::string& command) {
  const std::vector<Group> groups = groups_of(rows);
  std::ostringstream csv, md, choices;
  csv << "problem,method,instances,success_rate,success_low,success_high,out_of_reach,direct_when_out_of_reach,"
         "paired,tamp_success_paired,given_success_paired,touches_ood,symbolic_time_median_s,"
         "geometric_time_median_s,geometric_time_max_s,decision_time_median_s\n";
  md << "# TAMP evaluation\n\n`" << command << "`\n\n"
     << "Task success with its 95 % Wilson interval. *Direct when out of reach*: instances where the box starts "
        "out of the workspace and the one-step skeleton (pick the box directly) won. *Paired*: the same scenes with "
        "the correct skeleton given (`correct_skeleton`). *Decision*: symbolic planning plus every candidate "
        "planned (greedy: the first only).\n\n"
     << "| problem | method | task success | direct when out of reach | TAMP / given (paired) | touches OOD | "
        "symbolic median s | geometric median s (max) | decision median s |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<SummaryRow> chart;
  for (const Group& g : groups) {
    int n = 0, ok = 0, out_of_reach = 0, direct = 0, paired = 0, tamp_paired = 0, given_paired = 0, ood = 0;
    std::vector<double> symbolic, geometric, decision;
    std::map<std::string, int> chosen;
    for (const TampRecord* r : g.rows) {
      ++n;
      ok += r->success;
      if (!r->in_reach) {
        ++out_of_reach;
        direct += r->direct;
      }
      if (r->given_success >= 0) {
        ++paired;
        tamp_paired += r->success;
        given_paired += r->given_success;
      }
      ood += r->touches_ood;
      symbolic.push_back(r->symbolic_time_s);
      geometric.push_back(r->geometric_time_s);
      decision.push_back(r->symbolic_time_s + r->geometric_time_s);
      ++chosen[r->chosen < 0 ? "(no plan)" : r->chosen_skeleton];
    }
    const auto [lo, hi] = wilson_interval(ok, n);
    char line[512];
    std::snprintf(line, sizeof(line), "%s,%s,%d,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f\n", g.problem.c_str(),
                  g.method.c_str(), n, double(ok) / n, lo, hi, out_of_reach, direct, paired, tamp_paired, given_paired,
                  ood, median(symbolic), median(geometric), max_of(geometric), median(decision));
    csv << line;
    char times[160];
    std::snprintf(times, sizeof(times), "%.3f | %.2f (%.2f) | %.2f", median(symbolic), median(geometric),
                  max_of(geometric), median(decision));
    md << "| " << g.problem << " | " << g.method << " | " << pct(ok, n) << " | " << pct(direct, out_of_reach) << " | "
       << (paired ? std::to_string(tamp_paired) + " / " + std::to_string(given_paired) + " of " + std::to_string(paired)
                  : std::string("–"))
       << " | " << pct(ood, n) << " | " << times << " |\n";
    choices << "\n**" << g.problem << ", " << g.method << "** (" << n << " instances)\n\n";
    for (const auto& [skeleton, count] : chosen) choices << "- " << count << " × `" << skeleton << "`\n";
    SummaryRow row;
    row.task = g.problem;
    row.method = g.method;
    row.episodes = n;
    row.success_rate = double(ok) / n;
    row.success_low = lo;
    row.success_high = hi;
    double predicted = 0.0;
    for (const TampRecord* r : g.rows) predicted += r->predicted_success;
    row.predicted_success = predicted / n;
    chart.push_back(row);
  }
  md << "\n## Skeletons chosen\n" << choices.str();
  nn::write_file_atomically((std::filesystem::path(directory) / "summary.csv").string(), csv.str());
  nn::write_file_atomically((std::filesystem::path(directory) / "summary.md").string(), md.str());
  if (!chart.empty()) {
    write_summary_charts(directory, chart);
    std::filesystem::remove(std::filesystem::path(directory) / "subgoal_completion.png");  // not a TAMP figure
  }
}

}  // namespace stap::apps
