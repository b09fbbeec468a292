#!/usr/bin/env python3
"""Opens the VTK files `ancf run` writes with a real reader (meshio) and checks them against the scene and the
run's JSON report.

Usage: python3 tests/vtk/check_vtk.py PATH/TO/ancf

Each scene of this folder is copied to a temporary directory and run there (its `[output] vtk` is relative to
the scene file), so nothing is written into the repository. Per scene it checks:

- the `.pvd` collection lists the expected datasets (static: 2, timesteps 0 and 1; modal: one per mode,
  timestep = mode number) and each file exists;
- meshio reads every `.vtu`: the number of points and cells equals the mesh rule of docs/output.md
  (per layer an (n_x s + 1)[(n_y s + 1)] × 2 [× 2] grid, s = 4 sub-cells per element edge), the cells are quads
  (beam2d) or hexahedra, every layer id 0..L-1 owns the same number of cells, the element ids cover the mesh;
- point data `displacement` at the probe's material point (found by `material_coordinates`) equals the probe's
  displacement in the JSON to 1e-9 relative (static), or is the JSON mode shape at the probe scaled by one
  factor with the largest displacement equal to the stated `amplitude` (modal);
- points - displacement = the reference positions: the material coordinates for a straight body, points on the
  arc of radius R for a curved one; the reference state has zero displacement and zero strain;
- the strain cell data are finite 6-component tensors, non-zero in the loaded state.
"""

import json
import math
import shutil
import subprocess
import sys
import tempfile
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

try:
    import meshio
    import numpy as np
except ImportError as e:  # pragma: no cover - CI installs meshio first
    sys.exit(f"check_vtk.py: needs meshio and numpy ({e}); install with: python3 -m pip install meshio")

HERE = Path(__file__).resolve().parent
SUBDIVISIONS = 4
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print(f"  FAIL: {message}")
    return condition


def expected_counts(scene):
    body = scene["body"]
    layers = len(body["layers"])
    s = SUBDIVISIONS
    if body["element"] == "plate":
        nx, ny = body["elements"]
        return layers * (nx * s + 1) * (ny * s + 1) * 2, layers * nx * ny * s * s, "hexahedron"
    n = body["elements"]
    if body["element"] == "beam3d":
        return layers * (n * s + 1) * 4, layers * n * s, "hexahedron"
    return layers * (n * s + 1) * 2, layers * n * s, "quad"


def collection(pvd):
    root = ET.parse(pvd).getroot()
    check(root.get("type") == "Collection", f"{pvd}: VTKFile type {root.get('type')}")
    return [(float(d.get("timestep")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def point_at(mesh, at):
    """Index of the point whose material coordinates are `at` (padded to 3)."""
    material = mesh.point_data["material_coordinates"]
    target = np.array(list(at) + [0.0] * (3 - len(at)))
    distance = np.linalg.norm(material - target, axis=1)
    i = int(np.argmin(distance))
    check(distance[i] < 1e-12, f"no point at material coordinates {at} (nearest {distance[i]:.3e})")
    return i


def read(path, scene):
    mesh = meshio.read(path)
    points, cells, kind = expected_counts(scene)
    check(len(mesh.points) == points, f"{path.name}: {len(mesh.points)} points, expected {points}")
    check(len(mesh.cells) == 1 and mesh.cells[0].type == kind, f"{path.name}: cell blocks {mesh.cells}")
    block = mesh.cells[0].data
    check(len(block) == cells, f"{path.name}: {len(block)} cells, expected {cells}")
    check(block.min() >= 0 and block.max() < len(mesh.points), f"{path.name}: connectivity out of range")
    layers = np.asarray(mesh.cell_data["layer"][0])
    n_layers = len(scene["body"]["layers"])
    counts = [int(np.sum(layers == k)) for k in range(n_layers)]
    check(set(layers.tolist()) == set(range(n_layers)), f"{path.name}: layer ids {sorted(set(layers.tolist()))}")
    check(len(set(counts)) == 1, f"{path.name}: cells per layer {counts}")
    elements = np.asarray(mesh.cell_data["element"][0])
    n_elements = np.prod(scene["body"]["elements"])
    check(set(elements.tolist()) == set(range(int(n_elements))), f"{path.name}: element ids")
    strain = np.asarray(mesh.cell_data["green_lagrange_strain"][0])
    check(strain.shape == (cells, 6) and np.all(np.isfinite(strain)), f"{path.name}: strain {strain.shape}")
    return mesh


def check_reference(mesh, scene, name):
    """points − displacement are the reference positions."""
    reference = mesh.points - mesh.point_data["displacement"]
    material = mesh.point_data["material_coordinates"]
    radius = scene["body"].get("radius")
    if radius is None:
        error = np.max(np.abs(reference - material))
        check(error < 1e-12, f"{name}: reference positions differ from the material coordinates by {error:.3e}")
    else:
        # points on the reference line (normal coordinate 0) lie on the circle through the origin, centre (0, R)
        on_line = np.abs(material[:, 1]) < 1e-14
        r = np.hypot(reference[on_line, 0], reference[on_line, 1] - radius)
        error = np.max(np.abs(r - radius))
        check(on_line.sum() > 0 and error < 1e-6 * radius, f"{name}: reference line off the arc by {error:.3e}")
        # an offset fibre y lies on the circle of radius R - y, up to the element's section thinning |y| θ_e²/8
        # between the nodes (the normal gradient is interpolated linearly, ARCHITECTURE.md §6)
        y = material[:, 1]
        theta = scene["body"]["length"] / radius / scene["body"]["elements"]
        r = np.hypot(reference[:, 0], reference[:, 1] - radius)
        excess = np.abs(r - (radius - y)) - (np.abs(y) * theta**2 / 8 + 1e-6 * radius)
        check(np.max(excess) < 0, f"{name}: offset fibres off their arcs by up to {np.max(excess):.3e} too much")


def run(ancf, scene_path, work):
    scene = tomllib.loads(scene_path.read_text())
    copy = work / scene_path.name
    shutil.copy(scene_path, copy)
    out_json = work / (scene_path.stem + ".json")
    result = subprocess.run([ancf, "run", str(copy), "--json", str(out_json)], capture_output=True, text=True)
    if not check(result.returncode == 0, f"{scene_path.name}: ancf exited {result.returncode}: {result.stderr}"):
        return
    report = json.loads(out_json.read_text())
    out = work / scene["output"]["vtk"]
    kind = scene["analysis"]["kind"]
    pvd = out / f"{kind}.pvd"
    if not check(pvd.is_file(), f"{scene_path.name}: no {pvd}"):
        return
    datasets = collection(pvd)
    for _, f in datasets:
        check(f.is_file(), f"{pvd.name} lists {f.name}, which does not exist")
    if kind == "static":
        check([t for t, _ in datasets] == [0.0, 1.0], f"{pvd.name}: timesteps {[t for t, _ in datasets]}")
        reference = read(datasets[0][1], scene)
        solved = read(datasets[1][1], scene)
        check(np.max(np.abs(reference.point_data["displacement"])) == 0.0, "reference state: displacement ≠ 0")
        strain0 = np.max(np.abs(reference.cell_data["green_lagrange_strain"][0]))
        check(strain0 < 1e-12, f"reference state: strain {strain0:.3e}")
        check(np.max(np.abs(solved.cell_data["green_lagrange_strain"][0])) > 0.0, "solved state: zero strain")
        check_reference(solved, scene, scene_path.name)
        for probe in scene.get("probes", []):
            expected = np.array(report["probes"][probe["name"]]["displacement"])
            u = solved.point_data["displacement"][point_at(solved, probe["at"])][: len(expected)]
            error = np.max(np.abs(u - expected))
            check(error <= 1e-9 * np.max(np.abs(expected)),
                  f"{scene_path.name}: probe {probe['name']}: VTK {u} vs JSON {expected}")
    else:
        modes = report["modes"]
        check(len(datasets) == len(modes), f"{pvd.name}: {len(datasets)} datasets for {len(modes)} modes")
        check([t for t, _ in datasets] == [float(k + 1) for k in range(len(modes))], f"{pvd.name}: timesteps")
        length = scene["body"]["length"]
        for (t, f), mode in zip(datasets, modes):
            mesh = read(f, scene)
            check_reference(mesh, scene, f.name)
            frequency = float(np.ravel(mesh.field_data["frequency_hz"])[0])
            check(math.isclose(frequency, mode["frequency_hz"], rel_tol=1e-12),
                  f"{f.name}: frequency {frequency} vs JSON {mode['frequency_hz']}")
            amplitude = float(np.ravel(mesh.field_data["amplitude"])[0])
            u = mesh.point_data["displacement"]
            largest = np.max(np.linalg.norm(u, axis=1))
            check(math.isclose(amplitude, 0.1 * length, rel_tol=1e-12) and math.isclose(largest, amplitude,
                  rel_tol=1e-9), f"{f.name}: largest displacement {largest}, amplitude {amplitude}")
            for probe in scene.get("probes", []):
                shape = np.array(mode["probes"][probe["name"]])
                at = u[point_at(mesh, probe["at"])][: len(shape)]
                # the drawn displacement is the JSON shape times one positive factor
                k = int(np.argmax(np.abs(shape)))
                scale = at[k] / shape[k]
                check(scale > 0 and np.max(np.abs(at - scale * shape)) <= 1e-9 * np.max(np.abs(at)),
                      f"{f.name}: probe {probe['name']}: VTK {at} not a positive multiple of {shape}")
    print(f"  {scene_path.name}: {len(datasets)} datasets checked")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    ancf = str(Path(sys.argv[1]).resolve())
    print(f"check_vtk.py: meshio {meshio.__version__}")
    with tempfile.TemporaryDirectory() as work:
        for scene in sorted(HERE.glob("*.toml")):
            print(f"{scene.name}:")
            run(ancf, scene, Path(work))
    if failures:
        sys.exit(f"check_vtk.py: {len(failures)} check(s) failed")
    print("check_vtk.py: all VTK files read and checked")


if __name__ == "__main__":
    main()
