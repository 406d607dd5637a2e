"""The bridge between jamsim and LAMMPS (pair_style gran/hooke/history), shared by the
validation (tests/lammps/compare_lammps.py, docs/validation.md) and the benchmark
(bench/vs_lammps.py): the contact parameters both codes get, jamsim run files read as
arrays, a jamsim state exported to a LAMMPS data file, and the LAMMPS set-up of the
sheared slab between rough plates.

It lives in tools/, beside neither of its users: a test must not import the benchmark,
nor the benchmark a test, and the workflow never talks to LAMMPS."""
import math
import os
import subprocess

import h5py
import numpy as np

# ---- parameters shared by every scene (physics.md §1, the paper's values) ------------
K_N = 2.0e5
KT_OVER_KN = 2.0 / 7.0
GAMMA_N = 50.0
GAMMA_T = 0.0
DT = 1.0e-4
SKIN = 0.2


class Failure(Exception):
    """A command failed, or the codes disagree: the message says which."""


def fmt(x):
    """Every number handed to LAMMPS in full precision (round trip)."""
    return "%.17g" % x


def run(cmd, cwd, log, env=None):
    """Run a command in cwd with its output in the file `log`; Failure with its tail."""
    with open(os.path.join(cwd, log), "w") as out:
        p = subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=env)
    if p.returncode != 0:
        with open(os.path.join(cwd, log)) as f:
            tail = f.read()[-3000:]
        raise Failure("command failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), tail))


def contact_json(mu):
    """jamsim's contact section with the parameters LAMMPS gets in lammps_preamble."""
    return {"k_n": K_N, "kt_over_kn": KT_OVER_KN, "gamma_n": GAMMA_N, "gamma_t": GAMMA_T, "mu": mu,
            "cap": "total", "rotation": "project"}


def lammps_preamble(data_file, mu):
    """The LAMMPS set-up every comparison shares: lj units, spheres, x and y periodic,
    the data file with unit masses (a density of 6/pi does not give exactly 1), and the
    gran/hooke/history law with jamsim's parameters."""
    return f"""units lj
atom_style sphere
dimension 3
boundary p p f
newton off
comm_modify vel yes
atom_modify map array
read_data {data_file}
set group all mass 1.0
pair_style gran/hooke/history {fmt(K_N)} {fmt(KT_OVER_KN * K_N)} {fmt(GAMMA_N)} {fmt(GAMMA_T)} {fmt(mu)} 1
"""


def sheared_slab(sigma, box, ntop, skin, neigh_modify):
    """The slab between plates in LAMMPS, after lammps_preamble: grains (type 1) move,
    the bottom plate's spheres (type 2) are frozen, the top plate's (type 3) move as one
    rigid body in x and y under the shear stress sigma spread over its spheres; contacts
    within a plate are excluded, as in jamsim."""
    fx = sigma * box[0] * box[1] / ntop
    return f"""group grains type 1
group bottom type 2
group top type 3
pair_coeff * *
neighbor {fmt(skin)} bin
{neigh_modify} exclude type 2 2 exclude type 3 3 exclude type 2 3
timestep {fmt(DT)}
fix freeze bottom freeze
fix push top addforce {fmt(fx)} 0.0 0.0
fix plate top rigid single force * on on off torque * off off off
fix integrate grains nve/sphere
"""


def wrap(x, length):
    # as System::wrap in the engine (exact subtraction for small excursions)
    while x >= length:
        x -= length
    while x < 0:
        x += length
    return x


class JamsimRun:
    """Snapshots of a jamsim run file, as numpy arrays indexed by snapshot."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            g = f["/particles/grains"]
            self.box = np.array(g["box/edges"][()], dtype=float)
            self.steps = np.array(g["position/step"][()]).reshape(-1)
            self.pos = np.array(g["position/value"][()])
            self.img = np.array(g["image/value"][()])
            self.vel = np.array(g["velocity/value"][()])
            self.omega = np.array(g["angular_velocity/value"][()])
            self.pairs = np.array(f["/connectivity/contacts/value"][()])
            self.fn = np.array(f["/observables/contacts/normal_force/value"][()])
            self.ft = np.array(f["/observables/contacts/tangential_force/value"][()])
            self.bottom = np.array(f["/particles/bottom_plate/position"][()]) if "/particles/bottom_plate/position" in f else np.zeros((0, 3))
            self.top_ref = np.array(f["/particles/top_plate/position"][()]) if "/particles/top_plate/position" in f else np.zeros((0, 3))
            if len(self.top_ref):
                self.motion_frac = np.array(f["/particles/top_plate/motion_fraction/value"][()])
                self.motion_img = np.array(f["/particles/top_plate/motion_image/value"][()])
                self.plate_velocity_snapshots = np.array(f["/particles/top_plate/motion_velocity/value"][()])
            obs = f["/observables"]
            self.series_step = np.array(obs["kinetic_energy/step"][()]).reshape(-1) if "kinetic_energy" in obs else None
            self.plate_position = np.array(obs["plate_position/value"][()]) if "plate_position" in obs else None
            self.plate_velocity = np.array(obs["plate_velocity/value"][()]) if "plate_velocity" in obs else None
            self.bottom_stress = np.array(obs["bottom_wall_stress/value"][()]) if "bottom_wall_stress" in obs else None
        self.n = self.pos.shape[1]

    def snapshot(self, step):
        hit = np.nonzero(self.steps == step)[0]
        if len(hit) != 1:
            raise Failure("jamsim run has no snapshot at step %d" % step)
        return int(hit[0])

    def all_positions(self, t):
        """Grain, bottom-plate and top-plate positions at snapshot t, as the engine has them."""
        parts = [self.pos[t], self.bottom]
        if len(self.top_ref):
            top = self.top_ref.copy()
            for a in range(2):
                for k in range(len(top)):
                    top[k, a] = wrap(top[k, a] + self.motion_frac[t, a], self.box[a])
            parts.append(top)
        return np.concatenate(parts)

    def final_state(self):
        """The last snapshot as the state LAMMPS starts from (packing_data): every
        position (plate spheres included), the grains' images, velocities and angular
        velocities, and the top plate's velocity."""
        t = len(self.steps) - 1
        return {"box": self.box, "x": self.all_positions(t), "img": self.img[t], "v": self.vel[t], "w": self.omega[t],
                "ng": self.n, "nb": len(self.bottom), "nt": len(self.top_ref),
                "plate_v": self.plate_velocity_snapshots[-1]}

    def grain_loads(self, t):
        """Per-grain total contact force and torque at snapshot t, summed from the contact
        records, and the scales they are compared against: the sum of contact force
        magnitudes and of lever arm x tangential force magnitudes on each grain."""
        n = self.n
        x = self.all_positions(t)
        force = np.zeros((n, 3)); torque = np.zeros((n, 3))
        fscale = np.zeros(n); tscale = np.zeros(n); ncontacts = np.zeros(n, dtype=int)
        for c in range(self.pairs.shape[1]):
            i, j = (int(v) for v in self.pairs[t, c])
            if i < 0:
                continue
            fn, ft = self.fn[t, c], self.ft[t, c]
            r = x[i] - x[j]
            for a in range(2):
                r[a] -= self.box[a] * round(r[a] / self.box[a])
            nrm = r / math.sqrt(r @ r)
            f = fn + ft
            tq = -0.5 * np.cross(nrm, ft)  # lever arm D/2 for grains and plate spheres alike
            mag = math.sqrt(f @ f); tmag = 0.5 * math.sqrt(ft @ ft)
            force[i] += f; torque[i] += tq; fscale[i] += mag; tscale[i] += tmag; ncontacts[i] += 1
            if j < n:
                force[j] -= f; torque[j] += tq; fscale[j] += mag; tscale[j] += tmag; ncontacts[j] += 1
        return force, torque, fscale, tscale, ncontacts


def packing_data(init):
    """LAMMPS data file of the state `init` (JamsimRun.final_state): grains type 1, bottom
    plate type 2, top plate type 3, positions with %.17g, the grains' periodic images, the
    top plate's velocity on its spheres."""
    box, x, img, v, w, nb, nt, ng = init["box"], init["x"], init["img"], init["v"], init["w"], init["nb"], init["nt"], init["ng"]
    zlo, zhi = -2.0, box[2] + 2.0
    n = ng + nb + nt
    lines = ["LAMMPS data file: jamsim packing (jammap validation)", "", "%d atoms" % n, "3 atom types", "",
             "0 %s xlo xhi" % fmt(box[0]), "0 %s ylo yhi" % fmt(box[1]), "%s %s zlo zhi" % (fmt(zlo), fmt(zhi)), "",
             "Atoms # sphere", ""]
    for k in range(n):
        typ = 1 if k < ng else (2 if k < ng + nb else 3)
        ix, iy = (int(img[k][0]), int(img[k][1])) if k < ng else (0, 0)
        lines.append("%d %d 1 %s %s %s %s %d %d 0" % (k + 1, typ, fmt(6 / math.pi), fmt(x[k][0]), fmt(x[k][1]), fmt(x[k][2]), ix, iy))
    lines += ["", "Velocities", ""]
    for k in range(n):
        vv = list(v[k]) + list(w[k]) if k < ng else ([init["plate_v"][0], init["plate_v"][1], 0.0, 0, 0, 0] if k >= ng + nb else [0.0] * 6)
        lines.append("%d %s" % (k + 1, " ".join(fmt(c) for c in vv)))
    return "\n".join(lines) + "\n"
