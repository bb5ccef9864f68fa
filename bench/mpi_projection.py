#!/usr/bin/python3
"""Projection of the domain-decomposed LBM to many ranks from what bench/run_mpi_bench.sh measured
here: the per-rank update rate at two ranks (two cores sharing this machine's memory bandwidth,
as cores share a cluster node's), the halo bytes per fluid face voxel of a slab interface, and a
network model t = latency + bytes / bandwidth per message (the model's two numbers are
assumptions, given on the command line, defaults for 100 Gb/s InfiniBand). The example is the
paper scene's specimen at 0.05 mm: 1012 x 2360 x 254 voxels, flow along y (across the band), so
the slabs are layers of y.

usage: bench/mpi_projection.py bench-out/mpi [--latency-us 2] [--bandwidth-gbs 12] [--porosity 0.35]"""
import argparse
import glob
import json
import statistics

p = argparse.ArgumentParser()
p.add_argument("dir")
p.add_argument("--latency-us", type=float, default=2.0)
p.add_argument("--bandwidth-gbs", type=float, default=12.0)
p.add_argument("--porosity", type=float, default=0.35, help="pore fraction of the specimen")
a = p.parse_args()


def median(pattern, key):
    return statistics.median(json.load(open(f))[key] for f in glob.glob(f"{a.dir}/{pattern}"))


# measured: block2 (240 x 480 x 80 voxels) over 2 ranks x 1 thread; one slab interface of 240 x 80
rate_per_rank = median("block2_r2_t1_*.json", "mflups") / 2 * 1e6      # fluid-node updates / s / rank
halo_per_face_voxel = median("block2_r2_t1_*.json", "halo_bytes_per_step") / (240 * 80)  # bytes / step / interface voxel
porosity_measured = median("block2_r1_t1_*.json", "percolating_porosity")
# per fluid node: 19 double populations, the two 19-entry index tables, the node map, the result
# fields and the extrapolation's state (lbm::permeability_memory_bytes)
bytes_per_node = 19 * 8 + 2 * 19 * 4 + 8 + 5 * 8 + 4 * 8

n = (1012, 2360, 254)
voxels = n[0] * n[1] * n[2]
nodes = a.porosity * voxels
face = n[0] * n[2]
halo_bytes = halo_per_face_voxel * face * a.porosity / porosity_measured  # per interface per step
alpha, beta = a.latency_us * 1e-6, a.bandwidth_gbs * 1e9
print(f"measured here: {rate_per_rank / 1e6:.1f} MFLUPS per rank at 2 ranks, {halo_per_face_voxel:.2f} halo bytes per step per"
      f" interface voxel (porosity {porosity_measured:.3f})")
print(f"specimen: {n[0]} x {n[1]} x {n[2]} = {voxels / 1e6:.0f} M voxels, {nodes / 1e6:.0f} M fluid nodes at porosity {a.porosity};"
      f" network {a.latency_us:g} us + bytes / {a.bandwidth_gbs:g} GB/s per message\n")
print("| ranks | layers / rank | fluid nodes / rank | memory / rank | update / step | halo / step | step (overlapped) | step (not) | efficiency | steps / hour |")
print("|---|---|---|---|---|---|---|---|---|---|")
for ranks in (1, 2, 4, 8, 16, 32, 64, 128):
    update = nodes / ranks / rate_per_rank
    neighbours = 0 if ranks == 1 else 2
    halo = neighbours * (alpha + halo_bytes / beta)
    overlapped, serial = max(update, halo), update + halo
    print(f"| {ranks} | {n[1] / ranks:.0f} | {nodes / ranks / 1e6:.1f} M | {nodes / ranks * bytes_per_node / 2**30:.1f} GiB |"
          f" {update * 1e3:.1f} ms | {halo * 1e3:.2f} ms | {overlapped * 1e3:.1f} ms | {serial * 1e3:.1f} ms |"
          f" {update / serial:.1%} | {3600 / overlapped:,.0f} |")
print("\nEfficiency: the update's share of the step without overlap (its lower bound). The per-rank rate assumes one"
      " rank per core at this machine's bandwidth per core; a node whose cores share less bandwidth each runs slower.")
