#!/usr/bin/python3
"""Peak memory per particle of one jamsim build, the bench's way, repeated.

The figure of bench/vs_lammps.py's scaling() ("peak memory per particle"): the loaded
LxLx8 scaling packing (96: N = 104 134 particles), SCALING_STEPS[L] steps with the
bench's scene, /usr/bin/time -v maximum RSS minus a two-grain run's (memory_baseline),
per particle. Memory does not depend on the machine's load, so this needs no quiet
machine; repeated runs of one binary scatter by about +-6 B (docs/architecture.md,
"Speed, fourth round"), hence --reps.

    bench/memory_peak.py --jamsim build/engine/jamsim --cache bench/cache [--size 96] [--reps 3]

The packing is read from a copy in the work directory (bench/cache/scaling/loaded_L_*.h5,
made by `bench/vs_lammps.py --sizes L --no-write ...`). --sample also records VmRSS
every 2 ms of the first run and prints where the peak fell (seconds from the start and
the MB around it), which tells the steps' memory from the last frame's.
"""
import argparse
import glob
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vs_lammps as vs  # noqa: E402


def sample_rss(pid, out, stop):
    """VmRSS and VmHWM (kB) of `pid` every 2 ms into `out` as (seconds, rss, hwm)."""
    t0 = time.time()
    path = "/proc/%d/status" % pid
    while not stop.is_set():
        try:
            with open(path) as f:
                fields = dict(line.split(":", 1) for line in f if line.startswith(("VmRSS:", "VmHWM:")))
            out.append((time.time() - t0, int(fields["VmRSS"].split()[0]), int(fields["VmHWM"].split()[0])))
        except (OSError, KeyError, ValueError):
            return
        time.sleep(0.002)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--cache", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "cache"))
    ap.add_argument("--size", type=int, default=96)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--sample", action="store_true", help="sample VmRSS every 2 ms in the first run")
    ap.add_argument("--work", default=None)
    a = ap.parse_args()
    found = sorted(glob.glob(os.path.join(a.cache, "scaling", "loaded_%d_*.h5" % a.size)))
    if not found:
        sys.exit("memory_peak: no %s/scaling/loaded_%d_*.h5: run bench/vs_lammps.py --sizes %d --no-write first"
                 % (a.cache, a.size, a.size))
    work = a.work or tempfile.mkdtemp(prefix="jammap-memory-")
    os.makedirs(work, exist_ok=True)
    start = os.path.join(work, "loaded.h5")
    shutil.copyfile(found[-1], start)
    js = vs.Jamsim(os.path.abspath(a.jamsim), work)
    base_kb, _ = vs.memory_baseline(js, work)
    L = a.size
    steps = vs.SCALING_STEPS.get(L, 1000)
    sc = vs.scene([L, L, 8], vs.JAMMED_PHI, vs.MU, steps * vs.DT, steps * vs.DT)
    print("jamsim %s (%s); baseline (two-grain run) %d kB" % (a.jamsim, js.version, base_kb))
    per = []
    for rep in range(a.reps):
        samples, stop = [], threading.Event()
        if a.sample and rep == 0:
            # The same command as Jamsim.run(memory=True), started here so that its pid is known.
            js.write_scene(work, "mem", sc)
            cmd = ["/usr/bin/time", "-v", "taskset", "-c", "0", js.path, "run", "mem.json", "--from", start,
                   "-o", "mem.h5"] + (["--threads", str(a.threads)] if a.threads else [])
            with open(os.path.join(work, "mem.log"), "w") as log:
                p = subprocess.Popen(cmd, cwd=work, stdout=log, stderr=subprocess.STDOUT)
                child = None
                while child is None and p.poll() is None:
                    try:  # /usr/bin/time's child: the taskset, which execs jamsim
                        with open("/proc/%d/task/%d/children" % (p.pid, p.pid)) as f:
                            kids = f.read().split()
                        child = int(kids[0]) if kids else None
                    except OSError:
                        pass
                    time.sleep(0.001)
                th = threading.Thread(target=sample_rss, args=(child, samples, stop)) if child else None
                if th:
                    th.start()
                p.wait()
                stop.set()
                if th:
                    th.join()
            r = vs.read_jamsim_run(os.path.join(work, "mem.h5"))
            with open(os.path.join(work, "mem.log")) as f:
                import re
                r["max_rss_kb"] = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", f.read()).group(1))
        else:
            r = js.run(work, "mem", sc, start, threads=a.threads, memory=True)
        b = (r["max_rss_kb"] - base_kb) * 1024.0 / r["n"]
        per.append(b)
        print("  run %d: N = %d, %d steps, max RSS %d kB: %.0f B per particle" % (rep + 1, r["n"], r["steps"],
                                                                                 r["max_rss_kb"], b))
        if samples:
            end_t, hwm = samples[-1][0], samples[-1][2]
            # The peak was reached between the last sample below the final high-water
            # mark and the first at it.
            reached = next(t for t, _, h in samples if h == hwm)
            steady = [kb for t, kb, _ in samples if 0.3 * end_t < t < 0.7 * end_t]
            print("    VmRSS every 2 ms: %d samples over %.2f s; high-water mark %.1f MB reached by %.3f s"
                  " (%.3f s before the last sample); mid-run (30-70 %%) median %.1f MB (%.0f B per particle)"
                  % (len(samples), end_t, hwm / 1024, reached, end_t - reached,
                     statistics.median(steady) / 1024, (statistics.median(steady) - base_kb) * 1024.0 / r["n"]))
            around = [(t, kb) for t, kb, _ in samples if reached - 0.15 < t < reached + 0.05]
            print("    around the high-water mark (s: MB): " + " ".join("%.3f:%.1f" % (t, kb / 1024) for t, kb in around))
            tail = [(t, kb) for t, kb, _ in samples if t > end_t - 0.25]
            print("    last 0.25 s (s: MB): " + " ".join("%.3f:%.1f" % (t, kb / 1024) for t, kb in tail))
    print("peak memory per particle: median %.0f B over %d runs (%s)" % (statistics.median(per), len(per),
                                                                        ", ".join("%.0f" % b for b in per)))


if __name__ == "__main__":
    main()
