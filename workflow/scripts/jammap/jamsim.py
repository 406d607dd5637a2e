"""What the workflow asks jamsim before any job runs: `jamsim check SCENE [--print]`."""
import json
import math
import os
import subprocess

from .scenes import scene_text


class SceneError(Exception):
    """jamsim refused a scene; the message is jamsim's, without its "jamsim: FILE: " prefix."""


def built(jamsim):
    return os.access(jamsim, os.X_OK)


def check(jamsim, scene, effective=False):
    """Validate a scene with jamsim's own rules (raise SceneError with jamsim's message);
    with effective=True return the effective scene (the preset applied, every default
    filled in), as `jamsim check --print` prints it."""
    p = subprocess.run([jamsim, "check", "/dev/stdin"] + (["--print"] if effective else []),
                       input=scene_text(scene), text=True, capture_output=True)
    if p.returncode != 0:
        raise SceneError((p.stderr or p.stdout).strip().removeprefix("jamsim: ").removeprefix("/dev/stdin: "))
    return json.loads(p.stdout) if effective else None


def batch_list(scenes, packings, seeds, out_dir):
    """The `jamsim batch` list of one chunk: a SCENE FROM OUTPUT line per seed, the run
    files inside the batch directory. The list's words are split at white space and a
    word starting with `#` starts a comment, so a path with either cannot be written into
    it: refused here, naming the path, before any job runs (issue 19)."""
    lines = []
    for scene, packing, seed in zip(scenes, packings, seeds):
        words = [str(scene), str(packing), f"{out_dir}/seed~{seed}.h5"]
        for word in words:
            if any(c.isspace() for c in word) or word.startswith("#"):
                raise ValueError(f"batch: the path {word!r} has white space or starts with '#', which a "
                                 f"jamsim batch list cannot hold (move the work directory, or set batch.seeds: 1)")
        lines.append(" ".join(words) + "\n")
    return "".join(lines)


def collision_time(k_n, gamma_n, mass=1.0):
    """t_c = pi / sqrt(2 k_n/m - gamma_n^2/4), the binary collision time of two unit
    grains (docs/scene.md, "Time step"). jamsim derives the same t_c for dt_over_tc, but
    `jamsim check --print` does not print it (nor the effective dt), and the collision
    scenes need it before they are run: keep this the one Python copy."""
    return math.pi / math.sqrt(2 * k_n / mass - gamma_n ** 2 / 4)
