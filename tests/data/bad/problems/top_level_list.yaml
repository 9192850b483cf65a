# Bad input (a list, not a map); tests/errors/cases.yaml.
- name: bad
- hand: x.yaml
