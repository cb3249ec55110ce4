# A LionFly that hovers? The whole device optimised for lift-to-weight under limits an
# engineer would sign: the Sec. 4.4 redesign under the Sec. 5.1.1 process (1 um Parylene C
# membrane on SUEX), with the wing's size, a leading-edge spar, the pitch hinge, the
# transmission (links, offset, flexures O, A, B), the actuator, the frame and the drive free.
# Masses follow the design: the actuator's from its layers (PZT-5H and shim over its free
# + 2.16 mm clamped length) plus LF1203's 11.00 mg of electrodes and bond per its 2 x 16 mm
# part (0.34375 mg/mm^2: a larger part carries proportionally more); the transmission's
# from its film (crank and coupler of the 250 um rigid layer, as wide as the mean of the
# hinges they carry, the flexures) and a frame sized by the load it reacts: LF1203's
# 18.27 mg of frame per the 108.6 mN peak tip force the model gives it at its tested
# 75 VDC / 75 VAC (0.1682 mg/mN), the rated load a design variable held above the
# actuator's force at every mesh point; the moving links add their inertia; the pitch
# hinge counts its own mass; the spar along the leading edge (SUEX of the 250 um film)
# adds its mass and inertia and carries the wing's bending.
# The bimorph is driven biased (outer electrodes at 0 and a rail, the shim between: both
# layers along their poling), every layer's field held within PZT-5H's limits over the
# whole cycle (2 V/um along poling, half the 0.8 V/um coercive field against it; see
# flapopt/components/materials.py) instead of a stack voltage rating; the rail follows
# from the limits ((2.0 - 0.4) V/um x t_p), no amplifier rating is imposed.
# The spar's root stress is held to the SUEX strength with a safety factor 1.5 and its
# tip deflection to 10 % of the span (the rigid wing of the quasi-steady aerodynamics);
# the actuator's root strain from the transmission's load to 5.0e-4, the strain the model
# gives the LF1203 part at its tested drive (an assumption: no fatigue data of the part).
# The assembly condition (4.1) keeps a 0.1 mm margin (at 0 the toggle slider position
# r1_0 of (4.3) vanishes and its derivative is infinite).
# The exact slider-rocker kinematics (4.1)-(4.5) inside the NLP: with the linearised
# transmission of Sec. 4.2.2 a 12-variable optimum (lift/weight 2.67, crank 1.7 mm, 90
# deg stroke) falls to 0.69 when its orbit is solved with the exact kinematics.
# Bounds not set by the process (Sec. 5.1.1, flapopt/optimize/processes.py) are
# design-space choices: the wing 0.6-1.5x of the LF1203 planform in span and chord, a
# spar 0.1-3 mm wide and 20-250 um thick, hinges 0.5-6 mm wide and 0.1-2 mm long, crank
# 0.3-2.6 mm, coupler 1-6 mm, offset 0.1-2 mm, an actuator 8-20 mm free, 1-4 mm wide,
# 75-250 um piezo layers on a 50-200 um shim, a frame rated for 5-1000 mN, 40-400 Hz,
# |V_DC| <= 150 V.
name: hover
description: Whole-device lift-to-weight optimum of the LionFly redesign (Sec. 4.4, Sec. 5.1.1)
device: ../devices/lf1203_redesign.yaml
device_overrides:
  actuator.mass: null
  actuator.clamped_length: 2.16 mm
  actuator.extra_mass_per_area: 0.34375 mg/mm^2
  actuator.drive_scheme: biased
  actuator.rated_voltage: null
  transmission.mass: null
  transmission.link_thickness: 250 um
  transmission.frame_mass_per_load: 0.1682 mg/mN
  transmission.frame_rated_load: 108.6 mN
  wing.leading_edge_spar: {width: 0.5 mm, thickness: 100 um, material: SUEX}
problem: optimize
settings:
  environment: air
  kinematics: exact
  drive: {dc: 0 V, ac: 150 V}
  frequency: 123 Hz
  process: parylene_membrane
  objective: lift_per_weight
  design:
    # wing: size (the LF1203 planform scaled) and layers
    - {path: wing.planform.span_scale, lower: 0.6, upper: 1.5}
    - {path: wing.planform.chord_scale, lower: 0.6, upper: 1.5}
    - {path: wing.mass_properties.membrane_thickness, lower: 1 um, upper: 20 um, transform: log}
    - {path: wing.mass_properties.vein_thickness, lower: 20 um, upper: 250 um, transform: log}
    # the leading-edge spar, the wing's structure
    - {path: wing.leading_edge_spar.width, lower: 0.1 mm, upper: 3 mm, transform: log}
    - {path: wing.leading_edge_spar.thickness, lower: 20 um, upper: 250 um, transform: log}
    # pitch hinge
    - {path: wing.pitch_hinge.thickness, lower: 7.5 um, upper: 75 um, transform: log}
    - {path: wing.pitch_hinge.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: wing.pitch_hinge.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    # transmission: links (with the assembly condition (4.1)) and flexures O, A, B
    - {path: transmission.crank_length, lower: 0.3 mm, upper: 2.6 mm}
    - {path: transmission.coupler_link_length, lower: 1 mm, upper: 6 mm}
    - {path: transmission.vertical_offset, lower: 0.1 mm, upper: 2 mm}
    # one flexure dose (Fig. 5.1.1 d) makes O, A and B one thickness, as LF1203's 24.7 um
    # (Table 4.3.3); the pitch hinge keeps its own, as the redesign's 7.5 um (Sec. 4.4)
    - {path: flexures.O.thickness, lower: 7.5 um, upper: 75 um, transform: log,
       tied: [flexures.A.thickness, flexures.B.thickness]}
    - {path: flexures.O.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: flexures.O.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    - {path: flexures.A.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: flexures.A.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    - {path: flexures.B.width, lower: 0.5 mm, upper: 6 mm, transform: log}
    - {path: flexures.B.length, lower: 0.1 mm, upper: 2 mm, transform: log}
    # actuator (3.5)-(3.7): stiffness, force gain and mass from its geometry
    - {path: actuator.free_length, lower: 8 mm, upper: 20 mm}
    - {path: actuator.width, lower: 1 mm, upper: 4 mm}
    - {path: actuator.piezo_thickness, lower: 75 um, upper: 250 um}
    - {path: actuator.shim_thickness, lower: 50 um, upper: 200 um}
    # the frame's rated load (its mass follows)
    - {path: transmission.frame_rated_load, lower: 5 mN, upper: 1000 mN, transform: log}
    # drive
    - {path: drive.frequency, lower: 40 Hz, upper: 400 Hz}
    - {path: drive.dc, lower: -150 V, upper: 150 V}
    - {path: drive.ac, lower: 10 V, upper: 450 V}
  limits:
    yield_safety_factor: 1.5
    buckling: {safety_factor: 1.5, end_condition: fixed-fixed}
    max_flap_pp: 90 deg
    max_pitch: 60 deg
    toggle_margin: 5 deg
    min_assembly_margin: 0.1 mm
    max_actuator_strain: 5.0e-4
    piezo_field_safety_factor: 1.0
    wing_safety_factor: 1.5
    max_wing_tip_deflection: 0.1
  mesh: {intervals: 40, degree: 4, scheme: legendre}
  start: {start: 40 Hz, stop: 400 Hz, points: 73}
  # each start may take IPOPT's 500 iterations (the converged ones take 70-320), so which
  # starts finish does not depend on the machine; 120 s of wall time only as a safety net
  multistart: {starts: 24, seed: 1, sampling: latin_hypercube, max_iterations: 500}
  # the starts on two local Dask workers (`--workers N` for more): each start's outcome is
  # its own, so the record is the serial one, in about two thirds of the time here
  executor: {kind: dask, workers: 2}
  solve_time_limit: 120 s
  sensitivities: true
  pareto: {points: 5, lowest: 0.2}
