# App. B.1.3: the amplitude-dependent linear aerodynamic drag. LF1203 (75 VDC, linearised
# transmission, in air) with its pitch locked, the single flap coordinate of (B.4): the
# resonant flap amplitude the describing function (B.15) predicts, against the collocation
# orbit's flap amplitude (half peak-to-peak) at resonance (the largest over a 25-50 Hz
# branch, 0.125 Hz grid), over the drive amplitude. The pitch is locked by a pitch hinge ten
# times thicker (1000 x stiffer, (4.7)): the nonlinear model keeps its coordinates, the
# pitch stays below 0.1 deg, the wing meets the air at 90 deg.
name: appendix_b3_air
description: App. B.1.3 describing-function resonant amplitude against collocation, in air
device: ../devices/lf1203.yaml
device_overrides: {wing.pitch_hinge.thickness: 257.4 um}
problem: sweep
settings:
  over:
    - {path: drive.ac, values: [10 V, 25 V, 40 V, 55 V, 75 V]}
  analysis:
    - problem: periodic
      settings:
        environment: air
        kinematics: linearised
        drives: [{dc: 75 V, ac: 75 V}]
        frequency: {start: 25 Hz, stop: 50 Hz, points: 201}
        mesh: {intervals: 40, degree: 4}
    - problem: describing
      settings: {environment: air, kinematics: linearised, drive: {dc: 75 V, ac: 75 V}}
  outputs: [flap_amplitude_at_resonance_deg, amplitude_deg, flap_resonance_hz,
            natural_frequency_hz, equivalent_damping_ratio]
