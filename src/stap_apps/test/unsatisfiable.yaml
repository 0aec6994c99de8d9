# A task whose predicates cannot all hold: free(blue_box) forbids being under the rack. Used by the
# stap_sim_sample_unsatisfiable CTest: `stap_sim sample` must exit non-zero and name free(blue_box).
name: unsatisfiable
objects: [table, rack, blue_box]
skeleton: [pick(blue_box, table)]
initial_state: [on(rack, table), poslimit(rack), inworkspace(rack), aligned(rack),
                on(blue_box, table), under(blue_box, rack), free(blue_box)]
