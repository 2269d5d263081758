# pre-commit hooks that rgdsl provides to other repositories
# (https://pre-commit.com/#creating-new-hooks). Use them from a .pre-commit-config.yaml:
#
#   - repo: <this repository>
#     rev: <tag>
#     hooks:
#       - id: rgc-check
#       - id: rgc-fmt
- id: rgc-check
  name: rgc check
  description: Compile .rg grammars and fail on errors (rgc check).
  entry: rgc check
  language: python
  files: \.rg$
- id: rgc-fmt
  name: rgc fmt --check
  description: Fail if a .rg grammar is not in canonical format (rgc fmt --check).
  entry: rgc fmt --check
  language: python
  files: \.rg$
