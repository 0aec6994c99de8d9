#include "learning_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stap_nn/file_io.hpp"

namespace stap::apps {
namespace {

struct Series {
  std::string label;
  cv::Scalar colour;
  std::vector<cv::Point2d> points;  // (step, value)
};

struct Panel {
  cv::Rect area;
  double x_max = 1, y_min = 0, y_max = 1;
  cv::Point to_pixel(const cv::Point2d& p) const {
    const double u = x_max > 0 ? p.x / x_max : 0;
    const double v = y_max > y_min ? (p.y - y_min) / (y_max - y_min) : 0;
    return {area.x + static_cast<int>(std::lround(u * area.width)),
            area.y + area.height - static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * area.height))};
  }
};

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);

void put(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45, cv::Scalar colour = kInk) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::fabs(v) >= 1000 ? "%.0f" : "%.3g", v);
  return buf;
}

void draw_panel(cv::Mat& img, const Panel& panel, const std::string& y_label, const std::vector<Series>& series) {
  cv::rectangle(img, panel.area, kInk, 1);
  for (int i = 0; i <= 4; ++i) {
    const double y = panel.y_min + (panel.y_max - panel.y_min) * i / 4.0;
    const cv::Point left = panel.to_pixel({0, y});
    if (i > 0 && i < 4) cv::line(img, left, {panel.area.x + panel.area.width, left.y}, kGrid, 1);
    put(img, number(y), {panel.area.x - 48, left.y + 4}, 0.4);
    // x labels centred under their tick, the last one right-aligned so that it stays inside the image.
    const double x = panel.x_max * i / 4.0;
    const cv::Point bottom = panel.to_pixel({x, panel.y_min});
    const std::string label = number(x);
    int baseline = 0;
    const int width = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline).width;
    put(img, label, {bottom.x - (i == 4 ? width : width / 2), bottom.y + 16}, 0.4);
  }
  put(img, y_label, {panel.area.x + 6, panel.area.y + 16});
  int legend_y = panel.area.y + 16;
  for (const Series& s : series) {
    for (std::size_t i = 1; i < s.points.size(); ++i) {
      cv::line(img, panel.to_pixel(s.points[i - 1]), panel.to_pixel(s.points[i]), s.colour, 2, cv::LINE_AA);
    }
    if (s.points.size() == 1) cv::circle(img, panel.to_pixel(s.points[0]), 3, s.colour, cv::FILLED);
    const int x = panel.area.x + panel.area.width - 230;
    cv::line(img, {x, legend_y - 4}, {x + 20, legend_y - 4}, s.colour, 2);
    put(img, s.label, {x + 26, legend_y});
    legend_y += 16;
  }
}

void write_png(const std::string& path, const cv::Mat& img) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw nn::FileFormatError("cannot encode " + path);
  nn::write_file_atomically(path, std::string(png.begin(), png.end()));
}

// A finite value range of the series' points, padded; [0, 1] when there is none.
std::pair<double, double> value_range(const std::vector<Series>& series) {
  double lo = 1e300, hi = -1e300;
  for (const Series& s : series) {
    for (const auto& p : s.points) {
      if (std::isfinite(p.y)) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
    }
  }
  if (lo > hi) return {0.0, 1.0};
  if (hi - lo < 1e-9) return {lo - 0.5, hi + 0.5};
  return {std::min(0.0, lo), hi + 0.05 * (hi - lo)};
}

// Two panels over training steps: `top` on [0, 1], `bottom` on its own range.
void write_two_panels(const std::string& path, const std::string& title, double x_max, const std::string& top_label,
                      const std::vector<Series>& top, const std::string& bottom_label,
                      const std::vector<Series>& bottom) {
  cv::Mat img(560, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  put(img, title, {70, 24}, 0.6);
  const auto [lo, hi] = value_range(bottom);
  draw_panel(img, Panel{cv::Rect(70, 40, 800, 300), std::max(x_max, 1.0), 0.0, 1.0}, top_label, top);
  draw_panel(img, Panel{cv::Rect(70, 380, 800, 140), std::max(x_max, 1.0), lo, hi}, bottom_label, bottom);
  put(img, "training step", {420, 552});
  write_png(path, img);
}

}  // namespace

void write_critic_curves(const std::string& path, const std::string& title,
                         const std::vector<nn::CriticEvaluationRecord>& records) {
  Series auroc{"validation AUROC (min Q)", cv::Scalar(40, 160, 40), {}};
  Series ece{"validation ECE (min Q)", cv::Scalar(40, 40, 210), {}};
  Series train{"train loss (MSE per head)", cv::Scalar(200, 140, 60), {}};
  Series validation{"validation loss", cv::Scalar(160, 60, 160), {}};
  double x_max = 1;
  for (const auto& r : records) {
    const double x = static_cast<double>(r.step);
    x_max = std::max(x_max, x);
    auroc.points.emplace_back(x, r.validation_auroc);
    ece.points.emplace_back(x, r.validation_ece);
    if (std::isfinite(r.train_loss)) train.points.emplace_back(x, r.train_loss);
    validation.points.emplace_back(x, r.validation_loss);
  }
  write_two_panels(path, title, x_max, "AUROC / ECE", {auroc, ece}, "loss", {train, validation});
}

void write_actor_curves(const std::string& path, const std::string& title,
                        const std::vector<nn::ActorEvaluationRecord>& records, double target_entropy) {
  Series validation_q{"validation min Q at tanh(mu)", cv::Scalar(40, 160, 40), {}};
  Series train_q{"train min Q at sampled actions", cv::Scalar(200, 140, 60), {}};
  Series entropy{"entropy", cv::Scalar(160, 60, 160), {}};
  Series target{"target entropy", cv::Scalar(150, 150, 150), {}};
  double x_max = 1;
  for (const auto& r : records) {
    const double x = static_cast<double>(r.step);
    x_max = std::max(x_max, x);
    validation_q.points.emplace_back(x, r.validation_q);
    if (r.step > 0) train_q.points.emplace_back(x, r.train_q), entropy.points.emplace_back(x, r.entropy);
    target.points.emplace_back(x, target_entropy);
  }
  write_two_panels(path, title, x_max, "Q", {validation_q, train_q}, "entropy", {entropy, target});
}

void write_learning_curves(const std::string& path, const std::string& title,
                           const std::vector<nn::TrainingRecord>& training,
                           const std::vector<nn::EvaluationRecord>& evaluations) {
  cv::Mat img(560, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  put(img, title, {70, 24}, 0.6);
  double x_max = 1;
  for (const auto& r : training) x_max = std::max(x_max, static_cast<double>(r.step));
  for (const auto& r : evaluations) x_max = std::max(x_max, static_cast<double>(r.step));

  Series collect{"collect success (stochastic)", cv::Scalar(200, 140, 60), {}};
  Series eval{"eval success (deterministic)", cv::Scalar(40, 160, 40), {}};
  Series q{"eval mean Q", cv::Scalar(40, 40, 210), {}};
  Series loss{"critic loss (sum of MSEs)", cv::Scalar(160, 60, 160), {}};
  double loss_max = 0;
  for (const auto& r : training) {
    collect.points.emplace_back(r.step, r.collect_success_rate);
    loss.points.emplace_back(r.step, r.critic_loss);
    loss_max = std::max(loss_max, r.critic_loss);
  }
  for (const auto& r : evaluations) {
    eval.points.emplace_back(r.step, r.success_rate);
    q.points.emplace_back(r.step, r.mean_q);
  }
  Panel top{cv::Rect(70, 40, 800, 300), x_max, 0.0, 1.0};
  Panel bottom{cv::Rect(70, 380, 800, 140), x_max, 0.0, loss_max > 0 ? loss_max * 1.05 : 1.0};
  draw_panel(img, top, "success rate / Q", {collect, eval, q});
  draw_panel(img, bottom, "critic loss", {loss});
  put(img, "training step", {420, 552});

  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw nn::FileFormatError("cannot encode " + path);
  nn::write_file_atomically(path, std::string(png.begin(), png.end()));
}

}  // namespace stap::apps
