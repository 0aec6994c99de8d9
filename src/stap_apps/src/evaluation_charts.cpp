// The evaluation's bar charts (evaluation.hpp): grouped bars, one group per task, one colour per method.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluation.hpp"
#include "stap_nn/file_io.hpp"

namespace stap::apps {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(220, 220, 220), kWhite(255, 255, 255);

// Colours (BGR) in the order methods first appear; STAP's policy CEM gets the first, as in the paper.
const std::vector<cv::Scalar> kPalette{{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};

void put(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45, cv::Scalar colour = kInk) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

int text_width(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

std::vector<std::string> first_seen(const std::vector<SummaryRow>& rows, std::function<const std::string&(const SummaryRow&)> key) {
  std::vector<std::string> out;
  for (const SummaryRow& r : rows) {
    if (std::find(out.begin(), out.end(), key(r)) == out.end()) out.push_back(key(r));
  }
  return out;
}

// value(row) in [0, 1]; interval(row) gives whiskers (or nothing); marker(row) draws a tick (or NaN).
void draw_chart(const std::string& path, const std::string& title, const std::vector<SummaryRow>& rows,
                const std::function<double(const SummaryRow&)>& value,
                const std::function<std::pair<double, double>(const SummaryRow&)>& interval,
                const std::function<double(const SummaryRow&)>& marker, const std::string& marker_label) {
  const std::vector<std::string> tasks = first_seen(rows, [](const SummaryRow& r) -> const std::string& { return r.task; });
  const std::vector<std::string> methods =
      first_seen(rows, [](const SummaryRow& r) -> const std::string& { return r.method; });
  const int group_width = std::max(90, 14 * static_cast<int>(methods.size()) + 30);
  const int left = 60, top = 50, plot_height = 300, bottom = 120;
  const int width = left + group_width * static_cast<int>(std::max<std::size_t>(tasks.size(), 1)) + 30;
  // Wide enough for the title too: with few tasks the plot alone is narrower than it.
  const int canvas_width = std::max({width, 520, left + text_width(title, 0.6) + 20});
  cv::Mat img(top + plot_height + bottom, canvas_width, CV_8UC3, kWhite);
  put(img, title, {left, 28}, 0.6);
  auto y_of = [&](double v) { return top + plot_height - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * plot_height)); };
  for (int i = 0; i <= 4; ++i) {
    const int y = y_of(i / 4.0);
    cv::line(img, {left, y}, {width - 20, y}, kGrid, 1);
    char label[8];
    std::snprintf(label, sizeof(label), "%.2f", i / 4.0);
    put(img, label, {left - 44, y + 4}, 0.4);
  }
  const int bar = (group_width - 30) / static_cast<int>(std::max<std::size_t>(methods.size(), 1));
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const int x0 = left + static_cast<int>(t) * group_width + 15;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const auto row = std::find_if(rows.begin(), rows.end(),
                                    [&](const SummaryRow& r) { return r.task == tasks[t] && r.method == methods[m]; });
      if (row == rows.end()) continue;
      const int x = x0 + static_cast<int>(m) * bar;
      cv::rectangle(img, cv::Point(x, y_of(value(*row))), cv::Point(x + bar - 2, y_of(0.0)),
                    kPalette[m % kPalette.size()], cv::FILLED);
      const auto [lo, hi] = interval(*row);
      if (hi > lo) {
        const int cx = x + (bar - 2) / 2;
        cv::line(img, {cx, y_of(lo)}, {cx, y_of(hi)}, kInk, 1, cv::LINE_AA);
        cv::line(img, {cx - 2, y_of(lo)}, {cx + 2, y_of(lo)}, kInk, 1);
        cv::line(img, {cx - 2, y_of(hi)}, {cx + 2, y_of(hi)}, kInk, 1);
      }
      const double mark = marker(*row);
      if (std::isfinite(mark)) cv::line(img, {x, y_of(mark)}, {x + bar - 2, y_of(mark)}, kInk, 2);
    }
    // Task names, shortened as the paper does (hook_reach_1 → HR1).
    std::string label;
    for (std::size_t i = 0; i < tasks[t].size(); ++i) {
      if (i == 0 || tasks[t][i - 1] == '_') label += static_cast<char>(std::toupper(tasks[t][i]));
    }
    label = label.substr(0, label.size() - 1) + tasks[t].substr(tasks[t].rfind('_') + 1);
    put(img, label, {x0 + (group_width - 30 - text_width(label, 0.45)) / 2, top + plot_height + 18});
  }
  int lx = left, ly = top + plot_height + 45;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const int w = 22 + text_width(methods[m], 0.42) + 18;
    if (lx + w > img.cols - 10) {
      lx = left;
      ly += 20;
    }
    cv::rectangle(img, cv::Point(lx, ly - 10), cv::Point(lx + 14, ly + 2), kPalette[m % kPalette.size()], cv::FILLED);
    put(img, methods[m], {lx + 20, ly}, 0.42);
    lx += w;
  }
  if (!marker_label.empty()) put(img, marker_label, {left, ly + 24}, 0.4);
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  nn::write_file_atomically(path, std::string(png.begin(), png.end()));
}

}  // namespace

void write_summary_charts(const std::string& directory, const std::vector<SummaryRow>& rows) {
  const double nan = std::nan("");
  draw_chart((std::filesystem::path(directory) / "task_success.png").string(),
             "Task success (95 % interval) per task and method", rows,
             [](const SummaryRow& r) { return r.success_rate; },
             [](const SummaryRow& r) { return std::make_pair(r.success_low, r.success_high); },
             [](const SummaryRow& r) { return r.predicted_success; }, "black tick: mean predicted success");
  draw_chart((std::filesystem::path(directory) / "subgoal_completion.png").string(),
             "Sub-goal completion per task and method", rows,
             [](const SummaryRow& r) { return r.subgoal_completion; },
             [](const SummaryRow&) { return std::make_pair(0.0, 0.0); }, [nan](const SummaryRow&) { return nan; }, "");
}

}  // namespace stap::apps
