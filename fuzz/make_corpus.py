#!/usr/bin/env python3
"""Writes the seed corpora of the cloud, configuration and map-build fuzzers into fuzz/corpus/ (tiny valid
files of each encoding, deterministic). The fuzz_map_load seeds are maps saved by the library itself
(SurfelMap::save of two tiny clouds); regenerate them with the snippet at the end of this file."""
import math
import os
import random
import struct

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    d = os.path.join(ROOT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def grid(n=4, spacing=0.1, z=lambda x, y: 0.02 * x):
    return [(i * spacing, j * spacing, z(i * spacing, j * spacing)) for j in range(n) for i in range(n)]


def lzf_literals(data):
    out = bytearray()
    for k in range(0, len(data), 32):
        chunk = data[k:k + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd_header(fields, sizes, types, counts, n, data, width=None, height=1, version="0.7"):
    width = n if width is None else width
    return (f"# .PCD v{version} - seed\nVERSION {version}\nFIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\n"
            f"TYPE {' '.join(types)}\nCOUNT {' '.join(map(str, counts))}\nWIDTH {width}\nHEIGHT {height}\n"
            f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n")


def pcd_seeds():
    pts = grid()
    n = len(pts)
    put("fuzz_pcd", "ascii.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, n, "ascii") +
        "".join(f"{x:.3f} {y:.3f} {z:.3f}\n" for x, y, z in pts) )
    put("fuzz_pcd", "ascii_nan_rgb.pcd", pcd_header("x y z rgb".split(), [4] * 4, "FFFU", [1] * 4, 3, "ascii", width=3) +
        "0 0 0 4278190080\nnan nan nan 0\n1e30 -inf 2.5 16777215\n")
    put("fuzz_pcd", "binary.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, n, "binary").encode() +
        b"".join(struct.pack("<3f", *p) for p in pts))
    put("fuzz_pcd", "binary_double_padding.pcd",
        pcd_header("x y z _ intensity".split(), [8, 8, 8, 1, 2], "FFFUU", [1, 1, 1, 4, 1], 3, "binary").encode() +
        b"".join(struct.pack("<3d4BH", *p, 0, 0, 0, 0, 7) for p in pts[:3]))
    soa = b"".join(struct.pack("<f", p[k]) for k in range(3) for p in pts[:3])
    packed = lzf_literals(soa)
    put("fuzz_pcd", "binary_compressed.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, 3,
                                                         "binary_compressed").encode() +
        struct.pack("<II", len(packed), len(soa)) + packed)
    put("fuzz_pcd", "organized_v05.pcd", "VERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n0 0 0\n0.1 0 0\n0 0.1 0\n0.1 0.1 0.01\n")


def ply_seeds():
    pts = grid()
    n = len(pts)
    put("fuzz_ply", "ascii.ply", f"ply\nformat ascii 1.0\ncomment seed\nelement vertex {n}\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n" + "".join(f"{x} {y} {z}\n" for x, y, z in pts))
    put("fuzz_ply", "binary_le_double.ply",
        (f"ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty double x\nproperty double y\n"
         "property double z\nend_header\n").encode() + b"".join(struct.pack("<3d", *p) for p in pts))
    put("fuzz_ply", "binary_be_faces.ply",
        ("ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty list uchar int ids\nelement vertex 3\n"
         "property float x\nproperty uchar red\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n").encode() +
        struct.pack(">Bii", 2, 5, 6) + b"".join(struct.pack(">fBff", p[0], 200, p[1], p[2]) for p in pts[:3]) +
        struct.pack(">B3i", 3, 0, 1, 2))
    put("fuzz_ply", "ascii_lists_ints.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\nproperty short y\nproperty uchar z\n"
        "property list uchar float extra\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 2 0.5 0.25\n1 0 0 0\n0 1 1 1 nan\n3 0 1 2\n")


def config_seeds():
    put("fuzz_config", "empty.yaml", "")
    put("fuzz_config", "small.yaml", "map:\n  sampling_voxel_m: 0.2\n  neighbor_radius_m: 0.6\n  plane_fit: pca\n"
        "  preprocess:\n    voxel_leaf_m: 0.05\nrobot:\n  motion_model: dubins\n  turning_radius_m: 2.5\n"
        "  critics:\n    tilt_deg:\n      max: 25\nplanner:\n  planner: RRTstar\n")
    put("fuzz_config", "flow.yaml", "{map: {min_neighbors: 6, num_threads: 1}, robot: {check_body: true, height_m: 0.8,"
        " critics: {clearance_m: {min: 0, max: 0.25}}}}\n")
    put("fuzz_config", "anchors.yaml", "robot: &r\n  length_m: 1.2\n  width_m: 0.7\n# comment\nplanner:\n"
        "  planner: 'PRM*'\n  time_s: 2.5\n")


def build_seeds():
    rng = random.Random(1)
    for k, size in enumerate([16, 64, 300, 1200, 4000, 12000]):
        put("fuzz_map_build", f"random_{k}.bin", bytes(rng.randrange(256) for _ in range(size)))


if __name__ == "__main__":
    pcd_seeds()
    ply_seeds()
    config_seeds()
    build_seeds()

# fuzz_map_load seeds (built against the library; regenerate after a format change):
#   auto pts = ...a 1 m x 1 m plane at 0.1 m, and the same with a 0.5 m deck above part of it...;
#   surfel_nav::saveMap(surfel_nav::SurfelMap::build(pts), "fuzz/corpus/fuzz_map_load/plane.surfels");
# deck, plane and utm are format version 2 (FNV-1a checksum, still loaded); *_v3.surfels are the same maps
# saved again by version 3 (XXH64): surfel_nav::saveMap(surfel_nav::loadMap("deck.surfels"), "deck_v3.surfels").
