# adaptarm sim bench/many_arms/run_seven_dof.yaml — light PD + robust term (pd_light.yaml) on the seven_dof arm (the lockstep-rate row of the scale bench)
robot: seven_dof.yaml
controller: pd_light.yaml
scenario: sine.yaml
control_period: 0.001
