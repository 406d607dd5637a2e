"""The workflow's Python package (docs/workflow.md): shared by the rules and the scripts."""
