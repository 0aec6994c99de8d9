#include "stap_nn/training_budget.hpp"

#include <algorithm>
#include <cmath>

namespace stap::nn {

double cosine_learning_rate(double base, double final_fraction, std::int64_t warmup, std::int64_t total,
                            std::int64_t step) {
  if (step < warmup) return base * double(step + 1) / double(warmup);
  if (total <= warmup) return base;
  const double progress = std::clamp(double(step - warmup) / double(total - warmup), 0.0, 1.0);
  return base * (final_fraction + (1.0 - final_fraction) * 0.5 * (1.0 + std::cos(M_PI * progress)));
}

std::int64_t plan_steps(double budget_seconds, double elapsed_seconds, std::int64_t step, double step_seconds,
                        double eval_seconds, std::int64_t eval_every, std::int64_t cap) {
  if (budget_seconds <= 0) return cap;
  const double per_step = step_seconds + (eval_every > 0 ? eval_seconds / double(eval_every) : 0.0);
  const double left = std::max(0.0, budget_seconds - elapsed_seconds);
  auto planned = step + static_cast<std::int64_t>(per_step > 0 ? std::floor(left / per_step) : 0);
  if (cap > 0) planned = std::min(planned, cap);
  return std::max(planned, step);
}

}  // namespace stap::nn
