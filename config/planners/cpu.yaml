# Planner settings sized for a 2-core machine (stap::planning::PlannerPreset; every key is optional and
# defaults to these values). Sample counts are per plan (shooting) or per iteration (CEM), without the
# reference's ×4T scaling. Measured planning times: README, "Planning".
name: cpu
random_shooting: {init: random, samples: 10000}
policy_shooting: {init: policy, samples: 10000, sigma: 0.3}
random_cem: {init: random, samples: 1000, iterations: 10, elites: 10, keep_elites: true, initial_sigma: 1.0}
policy_cem: {init: policy, samples: 1000, iterations: 10, elites: 10, keep_elites: true, initial_sigma: 0.3,
             sigma_floor: 1.0e-4, momentum: 0.0}
# The uncertainty filter: per step the 10 samples of the largest Q std leave the elite selection, by the
# critic ensemble's (or the dataset skills' Q-heads') std, or by SCOD's (the reference's SCOD-CEM).
ensemble_policy_cem: {init: policy, samples: 1000, iterations: 10, elites: 10, initial_sigma: 0.3,
                      objective: {uncertainty_filter_per_step: 10}}
scod_policy_cem: {init: policy, samples: 1000, iterations: 10, elites: 10, initial_sigma: 0.3,
                  objective: {uncertainty_filter_per_step: 10}}
lcb_policy_cem: {init: policy, samples: 1000, iterations: 10, elites: 10, initial_sigma: 0.3,
                 objective: {kind: lcb, lcb_alpha: 1.0}}
# Candidates simulated from the current snapshot; no ×4T scaling; executed open loop (reference §6).
oracle: {init: policy, samples: 200, iterations: 5, elites: 10, initial_sigma: 0.3}
