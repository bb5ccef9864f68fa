"""`shearperm dem` on the command line: bad scenes get one line naming the file (and line) with a
non-zero exit and no summary; --set overrides keys; a run killed after a checkpoint and continued
with --resume writes the same history and summary, byte for byte, as an uninterrupted run.
Run by ctest with the shearperm binary as argument."""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_checks import one_line_failure  # noqa: E402

binary = sys.argv[1]
work = tempfile.mkdtemp(prefix="shearperm-dem-")
failures = []

GOOD = """
[[material]]
name = "glass"
young = 4.8e10
poisson = 0.2
density = 2800
friction = 0.3
restitution = 0.9

[[particle]]
material = "glass"
position = [-0.0101, 0.0, 0.0]
radius = 0.01
velocity = [10.0, 0.0, 0.0]

[[particle]]
material = "glass"
position = [0.0101, 0.001, 0.0]
radius = 0.01
velocity = [-10.0, 0.0, 0.0]

[run]
duration = 6e-5
dt = 1e-8
"""


def write(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def run(*args, **kw):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=300, **kw)


def expect_failure(label, scene_text, must_mention, extra=()):
    scene = write(label.replace(" ", "_") + ".toml", scene_text)
    out = os.path.join(work, "run_" + label.replace(" ", "_"))
    failures.extend(one_line_failure(label, run("dem", scene, "-o", out, *extra), must_mention))
    if os.path.exists(os.path.join(out, "summary.json")):
        failures.append(f"{label}: a summary.json was written")


expect_failure("unknown key", GOOD.replace("friction = 0.3", "friction = 0.3\nfrictoin = 0.2"), ".toml:8:")
expect_failure("unknown section", GOOD + "\n[output]\nevery = 3\n", "unknown key 'output'")
expect_failure("radius zero", GOOD.replace("radius = 0.01\nvelocity = [10.0", "radius = 0.0\nvelocity = [10.0"), "radius must be positive")
expect_failure("negative radius", GOOD.replace("radius = 0.01\nvelocity = [-10.0", "radius = -0.01\nvelocity = [-10.0"), ":19:")
expect_failure("same grain twice", GOOD.replace("position = [0.0101, 0.001, 0.0]", "position = [-0.0101, 0.0, 0.0]"), "overlap")
expect_failure("dt above critical", GOOD.replace("dt = 1e-8", "dt = 1e-3"), "critical")
expect_failure("unknown material", GOOD.replace('material = "glass"\nposition = [-0.0101', 'material = "steel"\nposition = [-0.0101'), "steel")
expect_failure("restitution out of range", GOOD.replace("restitution = 0.9", "restitution = 1.5"), "restitution")
expect_failure("young and shear modulus", GOOD.replace("young = 4.8e10", "young = 4.8e10\nshear_modulus = 2e10"), "not both")
expect_failure("syntax error", GOOD.replace("[run]", "[run"), ".toml:")
expect_failure("bad override", GOOD, "--set", extra=("--set", "nodot=3"))
expect_failure("override of a missing entry", GOOD, "particle", extra=("--set", "particle[7].radius=0.1"))

# a good run, and --set changing what it does
good = write("good.toml", GOOD)
res = run("dem", good, "-o", os.path.join(work, "good"))
if res.returncode != 0:
    failures.append(f"good scene failed: {res.stderr}")
else:
    summary = json.load(open(os.path.join(work, "good", "summary.json")))
    c = summary["contacts"]
    if len(c) != 1 or not (c[0]["i"] == 0 and c[0]["j"] == 1 and c[0]["max_overlap"] > 0 and c[0]["duration"] > 0):
        failures.append(f"good scene: contacts {c}")
    for key in ("first_time", "duration", "max_overlap", "max_normal_force"):
        if key not in c[0]:
            failures.append(f"contact record lacks {key}")
    p = summary["particles"]
    if len(p) != 2 or not all(k in p[0] for k in ("id", "velocity", "angular_velocity")):
        failures.append(f"particles: {p}")
    res2 = run("dem", good, "-o", os.path.join(work, "slow"), "--set", "particle[0].velocity=[5.0, 0.0, 0.0]",
               "--set", "particle[1].velocity=[-5.0, 0.0, 0.0]")
    s2 = json.load(open(os.path.join(work, "slow", "summary.json")))
    # Hertz: the overlap scales as v^(4/5)
    ratio = s2["contacts"][0]["max_overlap"] / c[0]["max_overlap"]
    if abs(ratio - 0.5 ** 0.8) > 0.01:
        failures.append(f"--set velocity: overlap ratio {ratio}, Hertz expects {0.5 ** 0.8}")

# a rigid body from the scene: grain 0 driven at 5 m/s along x hits a resting grain
body_scene = write("body.toml", GOOD.replace('velocity = [10.0, 0.0, 0.0]', 'velocity = [0.0, 0.0, 0.0]\nbody = 0')
                   .replace('velocity = [-10.0, 0.0, 0.0]', 'velocity = [0.0, 0.0, 0.0]')
                   .replace("[run]", "[[body]]\ndriven = \"xyz\"\nvelocity = [5.0, 0.0, 0.0]\n\n[run]"))
res = run("dem", body_scene, "-o", os.path.join(work, "body"))
if res.returncode != 0:
    failures.append(f"body scene failed: {res.stderr}")
else:
    b = json.load(open(os.path.join(work, "body", "summary.json")))
    v0, v1 = b["particles"][0]["velocity"], b["particles"][1]["velocity"]
    if v0 != [5.0, 0.0, 0.0] or v1[0] <= 0 or not b["contacts"]:
        failures.append(f"body scene: driven grain {v0}, pushed grain {v1}, contacts {b['contacts']}")
expect_failure("body without particles", GOOD.replace("[run]", "[[body]]\ndriven = \"x\"\n\n[run]"), "no particles")
expect_failure("body index out of range", GOOD.replace('velocity = [10.0, 0.0, 0.0]', 'velocity = [10.0, 0.0, 0.0]\nbody = 3'), "[[body]]")

# --resume: a longer scene killed once a checkpoint exists, then continued. The two grains rest on a
# frictional plane under gravity (at their Hertz overlap under their weight, 0.106 µm) while they
# slide, collide and part, so every checkpoint holds open contacts with their tangential springs:
# the resume must restore them.
long_scene = write("long.toml", GOOD.replace("duration = 6e-5", "duration = 4e-3").replace("dt = 1e-8", "dt = 2e-9\ngravity = [0.0, 0.0, -9.81]") +
                   "\n".join(["", "[[plane]]", 'material = "glass"', "point = [0.0, 0.0, -0.009999894]", "normal = [0.0, 0.0, 1.0]"]))
long_scene_text = open(long_scene).read().replace("[run]", "[run]\nhistory_every = 1000\ncheckpoint_every = 50000")
write("long.toml", long_scene_text)
env = dict(os.environ, OMP_NUM_THREADS="1")
ref = run("dem", long_scene, "-o", os.path.join(work, "ref"), env=env)
killed_dir = os.path.join(work, "killed")
proc = subprocess.Popen([binary, "dem", long_scene, "-o", killed_dir], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
deadline = time.time() + 120
while time.time() < deadline and not os.path.exists(os.path.join(killed_dir, "checkpoint.bin")) and proc.poll() is None:
    time.sleep(0.01)
proc.send_signal(signal.SIGKILL)
proc.wait()
if not os.path.exists(os.path.join(killed_dir, "checkpoint.bin")):
    failures.append("no checkpoint appeared before the run ended (make the scene longer)")
else:
    res = run("dem", long_scene, "-o", killed_dir, "--resume", env=env)
    if res.returncode != 0:
        failures.append(f"--resume failed: {res.stderr}")
    else:
        same_history = open(os.path.join(work, "ref", "history.csv")).read() == open(os.path.join(killed_dir, "history.csv")).read()
        a = json.load(open(os.path.join(work, "ref", "summary.json")))
        b = json.load(open(os.path.join(killed_dir, "summary.json")))
        for d in (a, b):
            d.pop("wall_s"), d.pop("loop_s"), d.pop("particle_steps_per_s")
        if not same_history:
            failures.append("--resume: history.csv differs from the uninterrupted run's")
        if a != b:
            failures.append("--resume: summary.json differs from the uninterrupted run's")
        # the plane contacts were open at every checkpoint: they last the whole run
        plane_contacts = [c for c in a.get("contacts", []) if str(c.get("j", "")).startswith("plane")]
        if len(plane_contacts) != 2 or any(c["duration"] < 0.99 * 4e-3 for c in plane_contacts):
            failures.append(f"--resume scene: the grains did not stay on the plane: {plane_contacts}")
        if os.path.exists(os.path.join(killed_dir, "checkpoint.bin")):
            failures.append("the checkpoint was left after the run completed")
    # a checkpoint of another scene is refused
    proc = subprocess.Popen([binary, "dem", long_scene, "-o", killed_dir], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while not os.path.exists(os.path.join(killed_dir, "checkpoint.bin")) and proc.poll() is None:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    res = run("dem", long_scene, "-o", killed_dir, "--resume", "--set", "material[0].friction=0.5", env=env)
    failures.extend(one_line_failure("--resume with another --set", res, "checkpoint"))
    # the same checkpoint as another format version writes it (the magic's last byte), then cut short
    ck = os.path.join(killed_dir, "checkpoint.bin")
    if os.path.exists(ck):
        data = open(ck, "rb").read()
        with open(ck, "wb") as f:
            f.write(data[:7] + b"7" + data[8:])
        failures.extend(one_line_failure("--resume of another version's checkpoint", run("dem", long_scene, "-o", killed_dir, "--resume", env=env),
                                         "format 7"))
        with open(ck, "wb") as f:
            f.write(data[: len(data) // 2])
        failures.extend(one_line_failure("--resume of a truncated checkpoint", run("dem", long_scene, "-o", killed_dir, "--resume", env=env),
                                         "checkpoint.bin"))

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("dem CLI: bad scenes rejected, --set applied, --resume reproduces the uninterrupted run")
