"""The state an experiment run starts from (issue 20): whether its packing was already
jammed before any stress came in. The preparation inflates frictionless grains to the
target φ (docs/scene.md, `prepare`); below the preparation's own jamming point the packing
has no contact network (mean contact number 0, no stress), above it the grains overlap
and press on the plates with a normal stress set by the overlap, not by σ. A stress cycle
or rotation from an unjammed packing shows how the applied stress builds a network; from
a jammed one, how a network already there answers a stress far below its pressure.

Read from the run file's first frame (t = 0: the packing as prepared, before the protocol
acts), else from the run's compact summary (jammap.experiment_summaries writes it there,
so a fresh clone has it without the file)."""

from . import summaries

FIELDS = ("start_normal_stress", "start_contacts")


def of_run_file(path):
    """{start_normal_stress: σ_zz (m/(D τ²)), start_contacts: mean contact number} of the
    run's first frame; None for a file without the stress or contact series."""
    import h5py
    with h5py.File(path, "r") as f:
        if "/observables/stress/value" not in f or "/observables/mean_contact_number/value" not in f:
            return None
        stress = f["/observables/stress/value"]
        contacts = f["/observables/mean_contact_number/value"]
        if stress.shape[0] == 0 or contacts.shape[0] == 0:
            return None
        return {"start_normal_stress": float(stress[0][2][2]), "start_contacts": float(contacts[0])}


def of_run(path, work):
    """The start state of a run under WORK: from its file, else from its summary's
    "start_state"; None when neither has it (a summary saved before it was recorded)."""
    return summaries.measured_or_saved(path, work, of_run_file, "start_state")
