#!/usr/bin/env python3
"""The caldem program under hostile arguments and faults (issue 39).

Usage: hostile_cli.py CALDEM WORK_DIR CASE. Each CASE is one ctest
(tests/CMakeLists.txt); it exits 1 with the reason when the claim fails.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

CALDEM, WORK, CASE = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
SEEDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "seeds")
LOCATED = __import__("re").compile(r":(\d+):(\d+): ")


def fail(why):
    print("FAILED:", why)
    sys.exit(1)


def run(*args, timeout=120, **kw):
    return subprocess.run([CALDEM, *args], capture_output=True, text=True, errors="replace", timeout=timeout,
                          stdin=subprocess.DEVNULL, **kw)


def located(err):
    return any(int(m.group(1)) >= 1 for m in LOCATED.finditer(err))


def seed_copy(name, edits=()):
    """A copy of a fuzz seed scenario (and its data files) in WORK, with text replaced."""
    for f in os.listdir(SEEDS):
        shutil.copy(os.path.join(SEEDS, f), WORK)
    path = os.path.join(WORK, name)
    text = open(path, encoding="utf-8").read()
    for old, new in edits:
        if old not in text:
            fail(f"the seed {name} has no {old!r}")
        text = text.replace(old, new, 1)
    open(path, "w", encoding="utf-8").write(text)
    return path


def edit_file(name, old, new):
    path = os.path.join(WORK, name)
    text = open(path, encoding="utf-8").read()
    if old not in text:
        fail(f"{name} has no {old!r}")
    open(path, "w", encoding="utf-8").write(text.replace(old, new, 1))


def case_threads_not_a_number():
    """Item 4: --threads abc and --threads 99999999999 aborted (rc 134)."""
    scenario = seed_copy("list.yaml")
    for value in ("abc", "99999999999", "0", "-3", ""):
        for command in ("run", "generate", "batch"):
            args = [command, scenario, "--threads", value, "--out", os.path.join(WORK, "out")]
            r = run(*args)
            if r.returncode != 2 or "--threads" not in r.stderr:
                fail(f"caldem {command} --threads {value!r}: exit {r.returncode}: {r.stderr.strip()[-200:]}")
    r = run("batch", scenario, "--jobs", "x", "--out", os.path.join(WORK, "out"))
    if r.returncode != 2:
        fail(f"batch --jobs x: exit {r.returncode}")
    if os.path.exists(os.path.join(WORK, "out")):
        fail("a refused command line wrote its output folder")


def refused_like_check(scenario, what):
    """Item 8: check refuses what run refuses before stepping, with a location; run claims no outputs."""
    c = run("check", scenario)
    if c.returncode != 1 or not located(c.stderr):
        fail(f"{what}: check exit {c.returncode}, {c.stdout.strip()} {c.stderr.strip()}")
    out = os.path.join(WORK, "out")
    r = run("run", scenario, "--out", out)
    if r.returncode != 1 or not located(r.stderr):
        fail(f"{what}: run exit {r.returncode}: {r.stderr.strip()[-300:]}")
    if "outputs of the last state were written" in r.stderr:
        fail(f"{what}: run claims outputs it did not write")
    if os.path.exists(out) and any(files for _, _, files in os.walk(out)):
        fail(f"{what}: the refused run left files in {out}")


def case_check_refuses_a_stiff_bond():
    refused_like_check(seed_copy("bonded.yaml", [("normal_stiffness: 1e13 N/m3", "normal_stiffness: 1e19 N/m3")]),
                       "a bond too stiff for the step")


def case_check_refuses_a_self_bond():
    scenario = seed_copy("bonded.yaml")
    edit_file("bed_bonds.csv", "0,1,2e-06", "1,1,2e-06")
    refused_like_check(scenario, "a self-bond")


def case_check_refuses_a_bond_across_100_cells():
    scenario = seed_copy("bonded.yaml")
    edit_file("bed.csv", "5,5,5.2,10,grain", "5,405000,5.2,10,grain")
    refused_like_check(scenario, "a bond spanning more than 100 cells")


def case_check_refuses_an_empty_particle_list():
    scenario = seed_copy("bonded.yaml", [("bonds:\n  csv: bed_bonds.csv\n", "")])
    open(os.path.join(WORK, "bed.csv"), "w").write("x,y,z,diameter,phase\n")
    refused_like_check(scenario, "an empty particle list")


def case_name_is_not_a_path():
    """Item 11: name: ../../x wrote outside the output root when --out was not given."""
    for name in ("../../escaped-by-name", "/tmp/caldem-absolute-by-name"):
        scenario = seed_copy("list.yaml", [("name: fuzz-list", "name: " + name)])
        cwd = os.path.join(WORK, "a", "b")
        os.makedirs(cwd, exist_ok=True)
        r = run("run", scenario, cwd=cwd)
        where = os.path.normpath(os.path.join(cwd, "caldem-out", name))
        escaped = [p for p in (where, "/tmp/caldem-absolute-by-name") if os.path.exists(p)]
        for p in escaped:
            shutil.rmtree(p, ignore_errors=True)
        if escaped or r.returncode != 1 or not located(r.stderr):
            fail(f"name {name!r}: exit {r.returncode}, wrote {escaped}: {r.stderr.strip()[-200:]}")


def long_run():
    """Hours of steps of a small bed without a process that would end it."""
    return seed_copy("lammps.yaml", [("run: {time: 60 ns}", "run: {steps: 400000000}"),
                                     ("output: {every: 10}", "output: {every: 1000000, progress: false}")])


def wait_for_steps(p, out, seconds=60):
    """Waits until the run holds its folder (or, failing that, has been running for 10 s), then a second."""
    end = time.time() + seconds
    started = time.time()
    while time.time() < end:
        if p.poll() is not None:
            fail(f"the run ended early: exit {p.returncode}: {p.stderr.read()[-300:]}")
        if os.path.exists(os.path.join(out, ".caldem.lock")) or time.time() - started > 10:
            time.sleep(1.0)
            return
        time.sleep(0.2)
    fail("the run did not start")


def interrupted(sig, code):
    """Item 14: SIGINT and SIGTERM killed the run with no outputs; now the step ends and they are written."""
    scenario = long_run()
    out = os.path.join(WORK, "out")
    p = subprocess.Popen([CALDEM, "run", scenario, "--out", out, "--threads", "1"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    time.sleep(0.5)
    wait_for_steps(p, out)
    p.send_signal(sig)
    try:
        _, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        fail("the run did not stop within 60 s of the signal")
    if p.returncode != code:
        fail(f"exit {p.returncode}, expected {code}: {err.strip()[-300:]}")
    for f in ("summary.json", "particles_final.csv", "timeseries.csv"):
        if not os.path.isfile(os.path.join(out, f)):
            fail(f"no {f} after the signal")
    summary = json.load(open(os.path.join(out, "summary.json")))
    if summary.get("status") != "interrupted" or summary.get("steps", 0) <= 0:
        fail(f"summary says {summary.get('status')} after {summary.get('steps')} steps")
    states = os.listdir(os.path.join(out, "states")) if os.path.isdir(os.path.join(out, "states")) else []
    if not states:
        fail("no state file to resume from")
    if any(".tmp" in f for f in os.listdir(out)):
        fail("temporary files left")
    # The state resumes (a smaller run: the scenario's end is near).
    short = seed_copy("lammps.yaml", [("run: {time: 60 ns}", f"run: {{steps: {summary['steps'] + 5}}}"),
                                      ("output: {every: 10}", "output: {every: 1000000, progress: false}")])
    r = run("run", short, "--resume", os.path.join(out, "states", states[0]), "--out", os.path.join(WORK, "resumed"))
    if r.returncode != 0:
        fail(f"the state of the interrupted run does not resume: {r.stderr.strip()[-300:]}")


def case_sigint_finishes_the_step_and_writes_the_outputs():
    interrupted(signal.SIGINT, 130)


def case_sigterm_finishes_the_step_and_writes_the_outputs():
    interrupted(signal.SIGTERM, 143)


def case_second_run_into_the_same_folder_is_refused():
    """Item 13: two runs into one --out mixed their files."""
    scenario = long_run()
    out = os.path.join(WORK, "out")
    p = subprocess.Popen([CALDEM, "run", scenario, "--out", out, "--threads", "1"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    try:
        time.sleep(0.5)
        wait_for_steps(p, out)
        r = run("run", seed_copy("list.yaml"), "--out", out, "--threads", "1", timeout=60)
        if r.returncode != 1 or "another caldem" not in r.stderr:
            fail(f"the second run: exit {r.returncode}: {r.stderr.strip()[-300:]}")
    finally:
        p.send_signal(signal.SIGTERM)
        p.communicate(timeout=60)
    # Once the first is done, the folder is free again.
    r = run("run", seed_copy("list.yaml"), "--out", out, "--threads", "1")
    if r.returncode != 0:
        fail(f"a run after the first ended: exit {r.returncode}: {r.stderr.strip()[-300:]}")


def case_unwritable_output_folder_is_found_before_stepping():
    """Item 14: an existing folder that cannot be written was found only at the end of the run."""
    scenario = long_run()
    start = time.time()
    r = run("run", scenario, "--out", "/proc/self", timeout=60)
    if r.returncode != 1 or "step 1" in r.stderr or time.time() - start > 30:
        fail(f"exit {r.returncode} after {time.time() - start:.0f} s: {r.stderr.strip()[-300:]}")


def case_resumed_process_says_its_curves_cover_the_resumed_part():
    """Item 14: the Kawakita fit of a resumed run fitted the resumed part only, silently."""
    scenario = seed_copy("list.yaml", [("output: {every: 20, progress: false}",
                                        "output: {every: 10, progress: false, state_every: 20}")])
    out = os.path.join(WORK, "first")
    r = run("run", scenario, "--out", out)
    if r.returncode != 0:
        fail(f"first run: {r.stderr[-300:]}")
    state = os.path.join(out, "states", sorted(os.listdir(os.path.join(out, "states")))[0])
    again = os.path.join(WORK, "again")
    r = run("run", scenario, "--resume", state, "--out", again)
    if r.returncode != 0:
        fail(f"resumed run: {r.stderr[-300:]}")
    warnings = json.load(open(os.path.join(again, "summary.json"))).get("warnings", [])
    if not any("resumed at step 20" in w for w in warnings):
        fail(f"summary.json warnings: {warnings}")


if __name__ == "__main__":
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    fn = globals().get("case_" + CASE)
    if not fn:
        fail("no case " + CASE)
    fn()
    print("ok:", CASE)
