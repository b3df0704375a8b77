# A planar three-link arm on a turntable, for the continuous-joint spec and tests: the same
# links as planar3r.yaml (1000, 800, 600 mm, parallel z axes), but joint 1 turns freely
# (continuous: no limits, one turn with a wrapping lattice, docs/semantics.md section 3) and
# joints 2 and 3 stop at +-150 deg.
# position = (1000 c1 + 800 c12 + 600 c123, 1000 s1 + 800 s12 + 600 s123, 0).
name: planar3r_turntable
units: { length: mm, angle: deg }
convention: standard_dh          # Rz(theta) Tz(d) Tx(a) Rx(alpha)
joints:
  - { name: turntable, d: 0, a: 1000, alpha: 0, continuous: true }
  - { name: elbow,     d: 0, a: 800,  alpha: 0, min: -150, max: 150 }
  - { name: wrist,     d: 0, a: 600,  alpha: 0, min: -150, max: 150 }
