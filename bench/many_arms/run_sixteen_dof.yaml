# adaptarm sim bench/many_arms/run_sixteen_dof.yaml — light PD + robust term (pd_light.yaml) on the sixteen_dof arm (the lockstep-rate row of the scale bench)
robot: sixteen_dof.yaml
controller: pd_light.yaml
scenario: sine.yaml
control_period: 0.001
