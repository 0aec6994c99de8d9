#pragma once

/// @file
/// The schedule of the dataset trainers (issue 13 §3): a wall-clock budget instead of the reference's fixed
/// step counts. The budget is turned into a step count once, after a short warm-up whose measured rate says
/// how many steps fit (evaluations included); from then on the run is a pure function of its step count, so
/// a resumed run — the plan is saved in its checkpoint — ends bit-identical to an uninterrupted one. The
/// learning rate warms up linearly, then decays along a cosine to a floor over the planned steps.

#include <cstdint>

namespace stap::nn {

/// Learning rate at `step` (0-based): base·(step + 1)/warmup during warm-up, then
/// base·(f + (1 − f)·½(1 + cos(π·progress))) with progress = (step − warmup)/(total − warmup) clamped to [0, 1]
/// and f = final_fraction. total ≤ warmup keeps the base rate after warm-up.
double cosine_learning_rate(double base, double final_fraction, std::int64_t warmup, std::int64_t total,
                            std::int64_t step);

/// Steps that fit: step + (budget − elapsed) / (step_seconds + eval_seconds / eval_every), at least `step`,
/// at most `cap` (cap ≤ 0: no cap). budget ≤ 0 means no budget: returns cap.
std::int64_t plan_steps(double budget_seconds, double elapsed_seconds, std::int64_t step, double step_seconds,
                        double eval_seconds, std::int64_t eval_every, std::int64_t cap);

}  // namespace stap::nn
