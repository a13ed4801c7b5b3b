# q_d = 0.2 sin t on every joint from rest at 0: a scenario for any joint count (scale bench).
name: sine_any_arm
duration: 2.0
trajectory: { type: sine, amplitude: 0.2, omega: 1.0 }
metrics: { window_start: 1.0 }
