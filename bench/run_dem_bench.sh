#!/usr/bin/env bash
# DEM benchmark (issue 4), side by side in one run on the same dense periodic packing (~14,000
# grains of the paper's PSD in a 21 mm cube), the same time step (0.2 of the Rayleigh step of the
# smallest grain) and number of steps: shearperm dem (Mindlin tangential, as the peers have no
# Thornton-Randall; 1 and 2 threads; the one-pair contact kernel and the vector one), LIGGGHTS (1
# and 2 MPI processes) and YADE (1 and 2 threads).
# Quartz (G = 29 GPa, nu = 0.15, 2650 kg/m3), mu = 0.5, restitution 0.5, no gravity.
# Prints particle-steps per second and the ratios; JSON lines in bench-out/dem.jsonl.
set -euo pipefail
build=${1:-build}
steps=${STEPS:-1000}
out=bench-out
bin="$build/bin/shearperm"
mkdir -p "$out/dem"
L=21e-3
[[ -f "$out/dem_pack.csv" ]] || "$bin" sample-packing --cell 0,0,0,$L,$L,$L --porosity 0.37 --seed 7 -o "$out/dem_pack.csv" >/dev/null
read -r dt n < <(/usr/bin/python3 - "$out/dem_pack.csv" <<'PY'
import math, sys
r = [float(l.split(",")[3]) for l in open(sys.argv[1]) if not l.startswith(("#", "x"))]
G, nu, rho = 29e9, 0.15, 2650.0
print(0.2 * math.pi * min(r) * math.sqrt(rho / G) / (0.1631 * nu + 0.8766), len(r))
PY
)
duration=$(/usr/bin/python3 -c "print($dt * $steps)")
cat > "$out/dem/bench.toml" <<TOML
[[material]]
name = "quartz"
shear_modulus = 29e9
poisson = 0.15
density = 2650
friction = 0.5
restitution = 0.5

[packing]
file = "../dem_pack.csv"
material = "quartz"

[box]
lo = [0.0, 0.0, 0.0]
hi = [$L, $L, $L]
periodic = "xyz"

[run]
duration = $duration
dt = $dt
tangential = "mindlin"
record_contacts = false
history_every = $steps
checkpoint_every = 100000000
TOML
sed 's/^record_contacts = false$/record_contacts = false\ncontact_kernel = "vector"/' "$out/dem/bench.toml" > "$out/dem/bench_vector.toml"
log="$out/dem.jsonl"
: > "$log"
echo "packing: $n grains, dt = $dt s, $steps steps" >&2
for w in 1 2; do
  echo "shearperm, $w thread(s)" >&2
  for kernel in "" _vector; do
    OMP_NUM_THREADS=$w "$bin" dem "$out/dem/bench$kernel.toml" -o "$out/dem/run$kernel""_t$w" --quiet |
      /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print(json.dumps({'code':'shearperm$kernel','workers':$w,'particles':d['particles'],'steps':d['steps'],'loop_s':d['loop_s'],'particle_steps_per_s':d['particle_steps_per_s']}))" >> "$log"
  done
  echo "LIGGGHTS, $w process(es)" >&2
  /usr/bin/python3 bench/peers/dem_peers.py liggghts "$out/dem_pack.csv" $L "$dt" "$steps" $w "$out/dem/liggghts" >> "$log"
  echo "YADE, $w thread(s)" >&2
  /usr/bin/python3 bench/peers/dem_peers.py yade "$out/dem_pack.csv" $L "$dt" "$steps" $w "$out/dem/yade" >> "$log"
done
/usr/bin/python3 - "$log" <<'PY'
import json, sys
rows = {(r["code"], r["workers"]): r for r in map(json.loads, open(sys.argv[1]))}
print("| code | threads / processes | particles | steps | loop s | particle-steps/s | shearperm / this | shearperm vector / this |")
print("|---|---|---|---|---|---|---|---|")
for code in ("shearperm", "shearperm_vector", "liggghts", "yade"):
    for w in (1, 2):
        r = rows[(code, w)]
        ratio = rows[("shearperm", w)]["particle_steps_per_s"] / r["particle_steps_per_s"]
        vector = rows[("shearperm_vector", w)]["particle_steps_per_s"] / r["particle_steps_per_s"]
        print(f"| {code} | {w} | {r['particles']} | {r['steps']} | {r['loop_s']:.2f} | {r['particle_steps_per_s']:.3g} | {ratio:.2f}x | {vector:.2f}x |")
for code in ("shearperm", "shearperm_vector"):
    s1, s2 = rows[(code, 1)]["particle_steps_per_s"], rows[(code, 2)]["particle_steps_per_s"]
    print(f"{code} speed-up from 1 to 2 threads: {s2 / s1:.2f}x")
PY
