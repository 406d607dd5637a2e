"""Loading a config: the JSON schema (workflow/schemas/config.schema.yaml) with one-line
errors that name the key, written as in jamsim's messages (grid.phi[1]: ...)."""
import json

import jsonschema
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate


def _path_of(error):
    """JSON path of a jsonschema error: grid.phi[0]."""
    out = ""
    for part in error.absolute_path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def message(error):
    """One line naming the key: `grid.phi[1]: expected a number ..., got "a"`."""
    path = _path_of(error)
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        where = path + "." if path != "(top level)" else ""
        return f"{where}{extra[0]}: unknown key (expected one of {', '.join(allowed)})"
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        where = path + "." if path != "(top level)" else ""
        return f"{where}{missing[0]}: required key missing"
    if error.validator == "minItems" and error.validator_value == 1:
        return f"{path}: expected a non-empty list (an empty grid axis gives no runs), got []"
    if error.validator == "not" and path == "scene":
        return ("scene: the grid keys (system.phi, system.seed, system.particles, contact.mu, "
                "protocol.sigma, stop.t_max, fidelity) are set by the workflow, not here")
    if path.startswith("map.") and error.validator in ("exclusiveMinimum", "minimum"):
        op = ">" if error.validator == "exclusiveMinimum" else ">="
        return f"{path}: expected a number {op} {error.validator_value}, got {json.dumps(error.instance)}"
    if path == "map.budget" and error.validator == "oneOf":
        return f"{path}: expected {{runs: N}} or {{cpu_seconds: S}}, got {json.dumps(error.instance)}"
    if error.validator == "oneOf" and error.context:
        deepest = max(error.context, key=lambda e: len(e.absolute_path))
        return message(deepest) if len(deepest.absolute_path) > len(error.absolute_path) else \
            f"{path}: expected a list of seeds or {{first, count}}, got {json.dumps(error.instance)}"
    return f"{path}: {error.message}"


def load(config, schema_path):
    """Check config against the schema (the first error stops the workflow, naming the
    key), then fill in the schema defaults."""
    with open(schema_path) as f:
        schema = yaml.safe_load(f)
    errors = sorted(jsonschema.Draft7Validator(schema).iter_errors(config),
                    key=lambda e: (len(list(e.absolute_path)), str(list(e.absolute_path))))
    if errors:
        raise WorkflowError("invalid config: " + message(errors[-1] if errors[-1].validator in
                            ("additionalProperties", "required") else errors[0]))
    validate(config, schema_path, set_default=True)
    return config


def shaping(config):
    """The part of the config that shapes the results (not where they go, the repro
    sample, resources, batching or the permission to write from uncommitted code): what the
    tables' hash and config.yaml record."""
    return {k: v for k, v in config.items()
            if k not in ("results", "build_dir", "repro", "resources", "batch", "allow_dirty")}
