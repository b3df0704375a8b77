# A continuous joint with limits: refused (docs/semantics.md section 3: a continuous joint has
# none), and a 'continuous' that is not true or false.
name: arm
units: { length: mm, angle: deg }
convention: standard_dh
joints:
  - { name: base,  d: 0, a: 1000, alpha: 0, continuous: true, min: -170, max: 170 }
  - { name: elbow, d: 0, a: 800,  alpha: 0, continuous: 1, min: -90, max: 90 }
