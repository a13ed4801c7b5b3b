# The paper case under computed torque, for bench/realtime: the loop is under test, not the law.
# RBF-SMC keeps adapting while a realtime plant holds the arm through a stall (safe mode), and on
# release its wound-up torque can diverge the simulated arm (NaN, the plant stops): a run of the
# bench would end early on this VM's stalls instead of measuring them.
robot: ../../config/robots/two_link_paper.yaml
controller: ../../config/controllers/computed_torque.yaml
scenario: ../../config/scenarios/paper_nominal.yaml
control_period: 0.001
plant_substep: 0.0001
