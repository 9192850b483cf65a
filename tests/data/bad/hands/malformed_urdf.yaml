# Bad input (a URDF that is not XML); tests/errors/cases.yaml.
name: broken
urdf: malformed.urdf
root_link: palm
fingers:
  - {name: a, tip_link: tip_a}
