# The whole-device hover design of hover.yaml (same device, limits, bounds and drive),
# redesigned for the devices that get built: every limit held with 99 % confidence
# (k = 2.3263 sigma, first order), so that 90 % of the devices meet all of them at once
# (at 90 % per limit only 73.1 % did: the ten binding limits fail on different devices),
# under the fabrication tolerances of lf1203_tolerances.yaml, with these changes (stated
# here, not measured):
#  - flexures O, A and B are one film (hover.yaml designs them as one thickness): one
#    draw moves all three, sigma 0.5 um (2 % of LF1203's 24.7 um, about that of the
#    designed 7.5-75 um films too);
#  - the widths of all three flexures and of the pitch hinge, sigma 10 um each
#    (photolithography), independent;
#  - the piezo layers' thickness, sigma 5 um (an assumption: about 4 % of a 127 um
#    PZT-5H plate, as the plates' thickness tolerance);
#  - as there: the pitch hinge (thinned film) 1 um, the initial flap angle 2 deg (bonded
#    by hand), the actuator's free length 0.1 mm (clamping).
# The back-off's sigma holds the drive at the design's (no per-device tuning); the
# Monte-Carlo verification drives every device at the design's drive too. The back-off
# steps are relaxed by half (relaxation 0.5): at k = 2.33 the plain iteration
# alternated between two designs (L/W 0.30 and 0.45) for all ten solves.
# Cost: hover.yaml's 24-start multistart is about 15 min here; this study keeps the main
# solve and a 4-start multistart (its summary says so: multistart.starts), then the
# back-off's ten relaxed warm re-solves and 3 x 1000 verification orbits: 4.2 min here
# (compiled kernels from a warm cache).
name: hover_robust
extends: hover.yaml
description: Whole-device hover design held with 99 % confidence per limit under fabrication tolerances (back-off)
settings:
  multistart: {starts: 4, seed: 1, sampling: latin_hypercube, max_iterations: 500}
  sensitivities: false
  pareto: null
  robust:
    method: backoff
    confidence: 0.99
    relaxation: 0.5
    tolerances:
      - {name: film, paths: [flexures.O.thickness, flexures.A.thickness, flexures.B.thickness],
         sigma: 0.5 um, why: one SUEX exposure dose}
      - {path: wing.pitch_hinge.thickness, sigma: 1 um, why: thinned pitch-hinge film}
      - {path: flexures.O.width, sigma: 10 um, why: photolithography}
      - {path: flexures.A.width, sigma: 10 um, why: photolithography}
      - {path: flexures.B.width, sigma: 10 um, why: photolithography}
      - {path: wing.pitch_hinge.width, sigma: 10 um, why: photolithography of the wing film}
      - {path: actuator.piezo_thickness, sigma: 5 um, why: PZT plate thickness (assumed)}
      - {path: transmission.initial_flap_angle, sigma: 2 deg, why: wing bonded by hand}
      - {path: actuator.free_length, sigma: 0.1 mm, why: bimorph clamping position}
    verify: {devices: 1000, seed: 7}
