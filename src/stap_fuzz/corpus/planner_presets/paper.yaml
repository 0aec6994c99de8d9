# The reference's planner settings (reference §6, configs/pybullet/planners/*.yaml): sample counts ×4T
# (4 action dimensions × T steps), as the reference scaled them from 2022-09-11 on. A 4-step task spends
# 160 000 samples per CEM iteration; expect minutes per plan on a 2-core machine.
name: paper
random_shooting: {init: random, samples: 100000, scale_samples_by_horizon: true}
policy_shooting: {init: policy, samples: 100000, sigma: 0.3, scale_samples_by_horizon: true}
random_cem: {init: random, samples: 10000, iterations: 10, elites: 10, keep_elites: true, initial_sigma: 1.0,
             scale_samples_by_horizon: true}
policy_cem: {init: policy, samples: 10000, iterations: 10, elites: 10, keep_elites: true, initial_sigma: 0.3,
             sigma_floor: 1.0e-4, momentum: 0.0, population_decay: 1.0, scale_samples_by_horizon: true}
# scod_policy_cem.yaml filters 100 per step (the reference multiplies that by 4T as well); the ensemble
# filter the same with the ensemble's std.
ensemble_policy_cem: {init: policy, samples: 10000, iterations: 10, elites: 10, initial_sigma: 0.3,
                      scale_samples_by_horizon: true, objective: {uncertainty_filter_per_step: 1600}}
scod_policy_cem: {init: policy, samples: 10000, iterations: 10, elites: 10, initial_sigma: 0.3,
                  scale_samples_by_horizon: true, objective: {uncertainty_filter_per_step: 1600}}
lcb_policy_cem: {init: policy, samples: 10000, iterations: 10, elites: 10, initial_sigma: 0.3,
                 scale_samples_by_horizon: true, objective: {kind: lcb, lcb_alpha: 1.0}}
oracle: {init: policy, samples: 200, iterations: 5, elites: 10, initial_sigma: 0.3}
