#!/usr/bin/python3
"""Bad input to the command line: one clear line on stderr naming the file, a non-zero exit, and no
output file left behind (docs/cli.md). Run by ctest with the shearperm binary as argument."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_checks import one_line_failure  # noqa: E402

binary = sys.argv[1]
work = tempfile.mkdtemp(prefix="shearperm-cli-")
failures = []


def write(name, text, mode="w"):
    path = os.path.join(work, name)
    with open(path, mode) as f:
        f.write(text)
    return path


def run(*args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=60)


def expect_failure(label, args, must_mention, output=None):
    failures.extend(one_line_failure(label, run(*args), must_mention))
    if output and any(f.startswith(os.path.basename(output).split('.')[0]) for f in os.listdir(os.path.dirname(output))):
        failures.append(f"{label}: an output file was left: {sorted(os.listdir(os.path.dirname(output)))}")


good = write("good.csv", "# box: 0,0,0,1e-3,1e-3,1e-3\nx,y,z,r\n5e-4,5e-4,5e-4,3e-4\n")
out_dir = os.path.join(work, "out")
os.mkdir(out_dir)
img = os.path.join(out_dir, "img.mhd")
box = ["--box", "0,0,0,1e-3,1e-3,1e-3", "--voxel", "1e-4"]

bad_csv = {
    "missing column": ("x,y,r\n1,2,3\n", "missing column 'z'"),
    "non-number": ("x,y,z,r\n1e-4,2e-4,three,1e-4\n", ":2:"),
    "NaN": ("x,y,z,r\n1e-4,NaN,1e-4,1e-4\n", ":2:"),
    "r <= 0": ("x,y,z,r\n1e-4,1e-4,1e-4,-2e-4\n", ":2:"),
}
for label, (text, mention) in bad_csv.items():
    path = write(label.replace(" ", "_") + ".csv", text)
    expect_failure(label, ["voxelize", path, *box, "-o", img], mention, img)
    expect_failure(label + " (surface-reference)", ["surface-reference", path, "--box", "0,0,0,1e-3,1e-3,1e-3"], path)
expect_failure("unreadable packing", ["voxelize", os.path.join(work, "nope.csv"), *box, "-o", img], "nope.csv", img)
expect_failure("box not a multiple of dx", ["voxelize", good, "--box", "0,0,0,1e-3,1e-3,1.05e-3", "--voxel", "1e-4", "-o", img], "whole number", img)
expect_failure("unknown method", ["voxelize", good, *box, "--method", "magic", "-o", img], "magic", img)
expect_failure("missing output dir", ["voxelize", good, *box, "-o", os.path.join(work, "nodir", "x.mhd")], "nodir")
expect_failure("unknown option", ["voxelize", good, *box, "--colour", "red", "-o", img], "--colour", img)

# a good image, then damaged copies of it
res = run("voxelize", good, *box, "-o", os.path.join(work, "ok.mhd"))
if res.returncode != 0:
    failures.append(f"good voxelize failed: {res.stderr}")
else:
    summary = json.loads(res.stdout)
    for key in ("voxels", "solid_fraction", "method", "wall_s"):
        if key not in summary:
            failures.append(f"voxelize JSON lacks {key}")
    raw = open(os.path.join(work, "ok.raw"), "rb").read()
    header = open(os.path.join(work, "ok.mhd")).read()
    write("trunc.raw", raw[:-10], "wb")
    expect_failure("truncated raw", ["morph", write("trunc.mhd", header.replace("ok.raw", "trunc.raw"))], "trunc.raw")
    expect_failure("header disagrees", ["morph", write("dims.mhd", header.replace("DimSize = 10 10 10", "DimSize = 10 10 11"))], "ok.raw")
    expect_failure("missing raw", ["morph", write("noraw.mhd", header.replace("ok.raw", "gone.raw"))], "noraw.mhd")
    expect_failure("not an image", ["morph", write("text.mhd", "hello world\n")], "text.mhd")
    # sizes that must not become an allocation: zero, and far beyond the data file
    expect_failure("DimSize 0", ["morph", write("zero.mhd", header.replace("DimSize = 10 10 10", "DimSize = 0 10 10"))], "DimSize")
    expect_failure("DimSize 10^9", ["perm", write("huge.mhd", header.replace("DimSize = 10 10 10", "DimSize = 1000000000 1000000000 10"))],
                   "2^48 voxels")
    expect_failure("DimSize 1000^3 beside 1000 bytes", ["morph", write("big.mhd", header.replace("DimSize = 10 10 10", "DimSize = 1000 1000 1000"))],
                   "truncated")
    res = run("morph", os.path.join(work, "ok.mhd"))
    m = json.loads(res.stdout)
    for key in ("porosity", "percolating_porosity_x", "percolating_porosity_y", "percolating_porosity_z", "euler_6",
                "euler_26", "surface_area", "surface_to_pore_volume"):
        if key not in m:
            failures.append(f"morph JSON lacks {key}")

    # perm: bad options and images with nothing to simulate
    ok_img = os.path.join(work, "ok.mhd")
    expect_failure("perm tau <= 0.5", ["perm", ok_img, "--tau", "0.5"], "--tau")
    expect_failure("perm wrong axis", ["perm", ok_img, "--axis", "w"], "--axis")
    write("solid.raw", b"\xff" * 1000, "wb")
    expect_failure("perm all solid", ["perm", write("solid.mhd", header.replace("ok.raw", "solid.raw"))], "all solid")
    expect_failure("perm --resume without --checkpoint", ["perm", ok_img, "--resume"], "--checkpoint")
    ck = os.path.join(work, "perm.ck")
    run("perm", ok_img, "--max-steps", "200", "--checkpoint", ck, "--checkpoint-every", "0")
    expect_failure("perm resume of another run's checkpoint", ["perm", ok_img, "--tau", "0.9", "--checkpoint", ck, "--resume"], ck)
    # the same checkpoint as another format version would write it (the magic's last byte), then
    # one whose population count is damaged: each one line, never an allocation of the count
    good_ck = open(ck, "rb").read()
    write("other_version.ck", good_ck[:7] + b"9" + good_ck[8:], "wb")
    expect_failure("perm resume of another version's checkpoint",
                   ["perm", ok_img, "--checkpoint", os.path.join(work, "other_version.ck"), "--resume"], "format 9")
    count_at = 8 + 8 + 8 + 8 + 4  # magic, fingerprint, step, previous, element size
    write("huge_count.ck", good_ck[:count_at] + (2**60).to_bytes(8, "little") + good_ck[count_at + 8:], "wb")
    expect_failure("perm resume of a checkpoint with a damaged count",
                   ["perm", ok_img, "--checkpoint", os.path.join(work, "huge_count.ck"), "--resume"], "truncated checkpoint")
    write("perm.ck", "garbage")
    expect_failure("perm resume of a damaged checkpoint", ["perm", ok_img, "--checkpoint", ck, "--resume"], ck)
    vti = os.path.join(work, "v.vti")
    res = run("perm", ok_img, "--axis", "z", "--max-steps", "300", "--vti", vti)
    if res.returncode == 0:
        import xml.etree.ElementTree as ET
        arrays = {a.get("Name"): a.text.split() for a in ET.parse(vti).getroot().iter("DataArray")}
        if len(arrays.get("velocity", [])) != 3 * 1000 or len(arrays.get("fluid", [])) != 1000:
            failures.append(f"perm --vti: wrong array sizes {[(k, len(v)) for k, v in arrays.items()]}")
        elif sum(map(int, arrays["fluid"])) == 0 or max(abs(float(x)) for x in arrays["velocity"]) == 0:
            failures.append("perm --vti: no fluid or no flow in the field")
    if res.returncode != 0:
        failures.append(f"perm on a good image failed: {res.stderr}")
    else:
        p = json.loads(res.stdout)
        for key in ("k", "k_darcy", "converged", "steps", "porosity", "mflups", "wall_s", "dissipation", "percolating",
                    "relative_change", "max_mach", "reynolds", "length", "area"):
            if key not in p:
                failures.append(f"perm JSON lacks {key}")

# inputs libFuzzer found (tests/fuzz/corpus/*/found-*, `make fuzz`), through the command line: each
# gets exit 2 and one line naming its file (they once gave a multi-line message, exit 1, or a crash)
corpus = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "corpus")
found = {
    "dem scene quoting a newline": ["dem", os.path.join(corpus, "fuzz_dem_scene", "found-newline-in-boolean.toml"), "-o", os.path.join(work, "f1")],
    "shear scene quoting a newline": ["shear", os.path.join(corpus, "fuzz_shear_scene", "found-newline-in-boolean.toml"), "-o", os.path.join(work, "f2")],
    "FIELD.json with a number beyond double": ["upscale", os.path.join(corpus, "fuzz_cell_field", "found-number-overflow.json")],
}
for label, args in found.items():
    expect_failure(label, args, os.path.basename(args[1]))
# a compaction scheme that does not exist: refused with the key and the two it may be, nothing written
small_scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "shear", "small.toml")
expect_failure("shear scene with an unknown relax scheme",
               ["shear", small_scene, "-o", os.path.join(work, "f3"), "--set", 'compaction.relax="sideways"'], "enthalpy")
if os.path.exists(os.path.join(work, "f3")) and os.listdir(os.path.join(work, "f3")):
    failures.append(f"shear with a bad relax scheme wrote {os.listdir(os.path.join(work, 'f3'))}")
if os.path.exists(os.path.join(work, "ok.mhd")):
    ck_found = os.path.join(work, "found-version-byte.ck")
    shutil.copy(os.path.join(corpus, "fuzz_lbm_checkpoint", "found-version-byte.ck"), ck_found)
    expect_failure("LBM checkpoint with a control byte for its version", ["perm", os.path.join(work, "ok.mhd"), "--checkpoint", ck_found, "--resume"],
                   "found-version-byte.ck")

# memory: an image beyond the machine is refused before it is allocated, with one line; the
# estimate matches the peak resident memory of a real solve
expect_failure("voxelize beyond memory", ["voxelize", good, "--box", "0,0,0,1,1,1", "--voxel", "1e-4", "-o", img], "memory", img)
if os.path.exists(os.path.join(work, "ok.mhd")):
    res = subprocess.run([binary, "perm", os.path.join(work, "ok.mhd")], capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, SHEARPERM_MEMORY_LIMIT="100000"))
    failures.extend(one_line_failure("perm beyond SHEARPERM_MEMORY_LIMIT", res, "memory"))


def peak_rss_bytes(args):
    """(JSON output, peak resident bytes) of one run of the binary."""
    proc = subprocess.Popen([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return (json.loads(out) if proc.returncode == 0 else None), usage.ru_maxrss * 1024


# a pore space of 100³ voxels (a simple cubic lattice of grains, 64% pores): the estimate against the
# peak resident memory above that of a 20³ image (the binary and its libraries)
pack = write("lattice.csv", "x,y,z,r\n" + "".join(f"{(i + 0.5) * 1e-4},{(j + 0.5) * 1e-4},{(k + 0.5) * 1e-4},4.5e-5\n"
                                               for i in range(10) for j in range(10) for k in range(10)))
for name, box, dx in (("rss_small", "0,0,0,4e-4,4e-4,4e-4", "2e-5"), ("rss_big", "0,0,0,1e-3,1e-3,1e-3", "1e-5")):
    run("voxelize", pack, "--box", box, "--voxel", dx, "--method", "raster", "-o", os.path.join(work, name + ".mhd"))
for precision in ("double", "float") if not os.environ.get("SHEARPERM_SANITIZED") else ():  # shadow memory
    small, small_rss = peak_rss_bytes(["perm", os.path.join(work, "rss_small.mhd"), "--max-steps", "100", "--precision", precision])
    big, big_rss = peak_rss_bytes(["perm", os.path.join(work, "rss_big.mhd"), "--max-steps", "100", "--precision", precision])
    if small is None or big is None:
        failures.append(f"memory estimate ({precision}): a perm run failed")
        continue
    ratio = (big_rss - small_rss) / big["memory_estimate_bytes"]
    print(f"perm memory estimate ({precision}, {big['fluid_nodes']} fluid nodes): {big['memory_estimate_bytes'] / 2**20:.1f} MiB, "
          f"peak resident above a 20³ run {(big_rss - small_rss) / 2**20:.1f} MiB (ratio {ratio:.3f})")
    if not 0.95 < ratio < 1.05:
        failures.append(f"memory estimate ({precision}): measured/estimated {ratio:.3f}, not within 5%")

if failures:
    print("\n".join(failures))
    print(f"0 passed, {len(failures)} failed")
    sys.exit(1)
print("all bad inputs rejected with one line and no output file")
