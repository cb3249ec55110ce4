# Sec. 2.2.1 / Fig. 2.2.3: web thickness b and flange thickness t of the PSNAV's T-beams
# that maximise E_MECH = u F, for L = 2 cm and h = 1 mm (a 1 mm PZT-5H chip), s = 1 mm
# (outer beams) and 2 mm (centre beam). PZT-5H of Table A.1.2; web actuation; the drive
# field 1 V/um of Sec. 2.2.1 (it scales the energy, not the optimum). The dissertation's
# optima are given as references.
name: tbeam_energy
description: T-beam cross-section maximising mechanical energy (Sec. 2.2.1, Fig. 2.2.3)
problem: tbeam_energy
settings:
  length: 2 cm
  height: 1 mm
  field: 1 V/um
  actuation: web
  electromechanical_coupling: true     # the k31^2 term of I_3,eff (Table A.1.1)
  beams:
    outer: {width: 1 mm, reference_web_thickness: 245 um, reference_flange_thickness: 331 um}
    centre: {width: 2 mm, reference_web_thickness: 490 um, reference_flange_thickness: 331 um}
  curve_points: 60
