# Bad input (not YAML: an unclosed list); tests/errors/cases.yaml.
name: bad
object: {shape: sphere, radius: [0.035
