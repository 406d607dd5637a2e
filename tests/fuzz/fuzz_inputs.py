#!/usr/bin/python3
"""Fuzz test: mutated scenes for jamsim, mutated run files (and tables) for jamana.

Every case is one process run under a per-case timeout. Allowed outcomes: exit 0, or a
clean non-zero exit (2 bad input, 3 numerical failure) with a one-line message on stderr.
(jamana repro and fit may also exit 1, their documented negative answer.)
A signal, a sanitizer report, a timeout, another exit code or a message of several lines
fails the test, which then prints the seed, the case and the input that did it (and keeps
the input under WORK/failures/). The cases follow from --seed alone, so a failure is
reproduced with the same seed and `--only CASE`.

    fuzz_inputs.py --jamsim J --jamana A --work DIR [--seed 1] [--scenes 2000]
                   [--runs 80] [--run-files 500] [--jobs 2] [--only CASE]

Run under the ASan/UBSan build (ctest -L fuzz in build-asan, tests/CMakeLists.txt).
"""
import argparse
import concurrent.futures
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mutate_run_file  # noqa: E402
import mutate_scene  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Exit codes each tool documents: jamsim 2 bad input, 3 numerical failure; jamana 2 bad
# input, and 1 for a negative answer (repro: the files differ; fit: no fit in these data).
ALLOWED_EXITS = {"jamsim": {0, 2, 3}, "jamana": {0, 2}, "jamana repro": {0, 1, 2}, "jamana fit": {0, 1, 2}}
ERROR_EXITS = {2, 3}  # these must come with one line on stderr
SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "UndefinedBehaviorSanitizer", "runtime error:",
                   "terminate called", "Segmentation fault", "stack-overflow")
SANITIZER_EXIT = 86  # ASAN_OPTIONS/UBSAN_OPTIONS exitcode: a report never looks like exit 2


class Case:
    """One command on one input: `argv` with {input} in it, the input's bytes and how it was made."""

    def __init__(self, name, argv, data, suffix, how, timeout, extra_files=None):
        self.name, self.argv, self.data, self.suffix, self.how, self.timeout = name, argv, data, suffix, how, timeout
        self.extra_files = extra_files or {}
        tool = "jamsim" if argv[1] in ("check", "run") else "jamana"  # by subcommand: any executable name
        self.allowed = ALLOWED_EXITS.get(f"{tool} {argv[1]}", ALLOWED_EXITS[tool])


def sanitizer_env():
    env = dict(os.environ)
    common = f"exitcode={SANITIZER_EXIT}:abort_on_error=0:print_stacktrace=1"
    # Leaks are not checked: HDF5 keeps library state for a process that exits early, and
    # the unit tests under ASan check leaks of our own code.
    # Ours come last, so they win over options the caller set (jammap.sh sets detect_leaks=1).
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + f":{common}:detect_leaks=0:allocator_may_return_null=1"
    env["UBSAN_OPTIONS"] = env.get("UBSAN_OPTIONS", "") + f":{common}:halt_on_error=1"
    env["OMP_NUM_THREADS"] = "1"
    return env


def run_case(case, work, env):
    """Runs one case: (None, argv, (seconds, exit code, stderr)) when it behaved, else
    (what went wrong, argv, stderr)."""
    directory = os.path.join(work, "cases", case.name)
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, "input" + case.suffix)
    with open(path, "wb") as f:
        f.write(case.data)
    for name, data in case.extra_files.items():
        with open(os.path.join(directory, name), "wb") as f:
            f.write(data)
    argv = [a.format(input=path, dir=directory) for a in case.argv]
    start = time.monotonic()
    # Its own session, so that a hung case is killed with everything it started (and only that).
    p = subprocess.Popen(argv, cwd=directory, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, err = p.communicate(timeout=case.timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return f"hung: no exit after {case.timeout} s", argv, ""
    stderr = err.decode("utf-8", "replace")
    seconds = time.monotonic() - start
    problem = judge(p.returncode, stderr, case.allowed)
    if problem is None:
        shutil.rmtree(directory, ignore_errors=True)
        return None, argv, (seconds, p.returncode, stderr.strip())
    return problem, argv, stderr


def judge(returncode, stderr, allowed):
    if returncode < 0:
        return f"killed by signal {-returncode} ({signal.Signals(-returncode).name})"
    if any(mark in stderr for mark in SANITIZER_MARKS) or returncode == SANITIZER_EXIT:
        return "sanitizer report or crash message"
    if returncode not in allowed:
        return f"exit {returncode} (allowed: {sorted(allowed)})"
    if returncode in ERROR_EXITS:
        lines = [line for line in stderr.splitlines() if line.strip()]
        if len(lines) != 1:
            return f"exit {returncode} with {len(lines)} lines on stderr (expected one line saying what is wrong)"
    return None


def show_input(case, limit=1500):
    data = case.data
    if len(data) <= limit:
        try:
            return data.decode("utf-8")
        except UnicodeDecodeError:
            return "bytes " + data.hex()
    return f"{len(data)} bytes, begins {data[:200]!r}"


# ---- the base inputs ------------------------------------------------------------------

def base_scenes(jamsim, env):
    """Scene texts to mutate: the examples, their effective forms (every key present, from
    `jamsim check --print`) and one scene per protocol type."""
    texts = {}
    for name in ("collision", "shear"):
        with open(os.path.join(REPO, "examples", name + ".json")) as f:
            texts[name] = f.read()
        printed = subprocess.run([jamsim, "check", "--print", os.path.join(REPO, "examples", name + ".json")],
                                 capture_output=True, text=True, env=env)
        if printed.returncode == 0 and printed.stdout.lstrip().startswith("{"):
            texts[name + "-effective"] = printed.stdout
    for name, scene in mutate_scene.PROTOCOL_SCENES.items():
        texts[name] = json.dumps(scene, indent=1)
    return texts


def make_run_files(jamsim, work, env):
    """Small run files for jamana made by this jamsim: a collision, a short slab run with
    snapshots, a cycle and a rotation. Returns {name: path}."""
    directory = os.path.join(work, "base")
    os.makedirs(directory, exist_ok=True)
    made = {}
    for name, scene in mutate_scene.RUN_FILE_SCENES.items():
        scene_path = os.path.join(directory, name + ".json")
        out = os.path.join(directory, name + ".h5")
        with open(scene_path, "w") as f:
            json.dump(scene, f)
        if not os.path.exists(out):
            p = subprocess.run([jamsim, "run", scene_path, "-o", out], capture_output=True, text=True, env=env,
                               timeout=600)
            if p.returncode != 0:
                raise SystemExit(f"fuzz: cannot make the base run file {name}: {p.stderr.strip()}")
        made[name] = out
    return made


# ---- the cases -------------------------------------------------------------------------

def scene_cases(rng, jamsim, texts, count):
    names = sorted(texts)
    for i in range(count):
        base = names[rng.randrange(len(names))]
        data, how = mutate_scene.mutate(texts[base], rng)
        yield Case(f"check-{i}", [jamsim, "check", "{input}"], data, ".json", f"check: {base}: {how}", 30)


def run_cases(rng, jamsim, count):
    """Bounded `jamsim run` of a mutated two-grain collision: the mutations leave the run's
    duration alone (mutate_scene.COST_KEYS), so a case that does not end in time hung."""
    text = json.dumps(mutate_scene.TINY_RUN_SCENE)
    for i in range(count):
        data, how = mutate_scene.mutate(text, rng, protect=mutate_scene.COST_KEYS)
        yield Case(f"run-{i}", [jamsim, "run", "{input}", "-o", "{dir}/out.h5"], data, ".json",
                   f"run: tiny collision: {how}", 60)


def run_file_cases(rng, jamana, run_files, count):
    commands = mutate_run_file.COMMANDS
    for i in range(count):
        command, base, extra = commands[rng.randrange(len(commands))]
        with open(run_files[base], "rb") as f:
            original = f.read()
        data, how = mutate_run_file.mutate(original, rng)
        argv = [jamana, command, "{input}"] + extra
        if command == "repro":
            argv = [jamana, "repro", run_files[base], "{input}"]
        yield Case(f"{command}-{i}", argv, data, ".h5", f"jamana {command}: {base}.h5: {how}", 60)


def table_cases(rng, jamana, count):
    """`jamana fit` on mutated CSV tables."""
    for i in range(count):
        law, text = mutate_run_file.FIT_TABLES[rng.randrange(len(mutate_run_file.FIT_TABLES))]
        data, how = mutate_scene.mutate_bytes(text.encode(), rng)
        yield Case(f"fit-{i}", [jamana, "fit", "{input}", "--law", law], data, ".csv", f"jamana fit --law {law}: {how}", 30)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jamsim", required=True)
    parser.add_argument("--jamana", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scenes", type=int, default=2000, help="mutated scenes for jamsim check")
    parser.add_argument("--runs", type=int, default=80, help="mutated tiny scenes for jamsim run")
    parser.add_argument("--run-files", type=int, default=500, help="mutated run files for jamana")
    parser.add_argument("--tables", type=int, default=100, help="mutated tables for jamana fit")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--only", help="run this case alone (its name as a failure prints it)")
    args = parser.parse_args()

    # Cases run in their own directories: every path absolute.
    args.jamsim, args.jamana, args.work = (os.path.abspath(p) for p in (args.jamsim, args.jamana, args.work))
    env = sanitizer_env()
    os.makedirs(args.work, exist_ok=True)
    started = time.monotonic()
    texts = base_scenes(args.jamsim, env)
    run_files = make_run_files(args.jamsim, args.work, env)
    # Each family draws from its own stream, so changing one count leaves the others' cases
    # alone. Cases are made as they are run (a few in flight), not all held in memory.
    def all_cases():
        yield from scene_cases(random.Random(f"{args.seed}-scenes"), args.jamsim, texts, args.scenes)
        yield from run_cases(random.Random(f"{args.seed}-runs"), args.jamsim, args.runs)
        yield from run_file_cases(random.Random(f"{args.seed}-run-files"), args.jamana, run_files, args.run_files)
        yield from table_cases(random.Random(f"{args.seed}-tables"), args.jamana, args.tables)

    failures = []
    messages = []  # every case's exit code and message, for reading (WORK/messages.tsv)
    slowest = (0.0, "")
    count = 0

    def collect(done):
        nonlocal slowest
        for future in done:
            case = in_flight.pop(future)
            problem, argv, detail = future.result()
            if problem is None:
                seconds, code, message = detail
                if seconds > slowest[0]:
                    slowest = (seconds, case.name)
                messages.append(f"{case.name}\t{code}\t{message}")
            else:
                failures.append((case, problem, argv, detail))

    in_flight = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for case in all_cases():
            if args.only and case.name != args.only:
                continue
            count += 1
            in_flight[pool.submit(run_case, case, args.work, env)] = case
            if len(in_flight) >= 4 * args.jobs:
                done, _ = concurrent.futures.wait(in_flight, return_when=concurrent.futures.FIRST_COMPLETED)
                collect(done)
        collect(list(in_flight))
    if args.only and count == 0:
        raise SystemExit(f"fuzz: no case {args.only} with seed {args.seed}")

    with open(os.path.join(args.work, "messages.tsv"), "w") as f:
        f.write("\n".join(sorted(messages)) + "\n")
    failures.sort(key=lambda f: f[0].name)
    for case, problem, argv, stderr in failures[:20]:
        kept = os.path.join(args.work, "failures", case.name + case.suffix)
        os.makedirs(os.path.dirname(kept), exist_ok=True)
        with open(kept, "wb") as f:
            f.write(case.data)
        print(f"FAIL {case.name} (seed {args.seed}): {problem}\n  made by: {case.how}\n"
              f"  command: {' '.join(argv)}\n  input kept in {kept}: {show_input(case)}\n"
              f"  stderr: {stderr.strip()[-3000:]}\n  again: {sys.argv[0]} ... --seed {args.seed} --only {case.name}\n")
    elapsed = time.monotonic() - started
    print(f"fuzz: seed {args.seed}, {count} cases ({args.scenes} scenes for check, {args.runs} for run, "
          f"{args.run_files} run files, {args.tables} tables) in {elapsed:.0f} s; slowest {slowest[1]} "
          f"{slowest[0]:.1f} s")
    print(f"fuzz: {count - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
