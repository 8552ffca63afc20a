"""Do the mesh readers of ``robots convert`` put a published description's
COLLADA visuals where its STL collision meshes are?

A ROS description ships each link twice, a detailed COLLADA visual and a
coarse STL collision mesh of the same shape in the same link frame: if the
COLLADA reader (up axis, unit, node transforms) misplaced a visual, the
two would disagree by far more than the collision mesh's coarseness. For
every pair of a .dae and an .stl file with the same name under the given
folders (e.g. meshes/ur5/visual/base.dae and meshes/ur5/collision/
base.stl), this prints both files' axis-aligned bounds and the largest
difference between them.

    python benchmarks/mesh_bounds.py universal_robot/ur_description/meshes \\
        franka_ros/franka_description/meshes
"""

import argparse
import collections
import time
from pathlib import Path

import numpy as np

from incapability.models.meshes import ReadCollada, ReadStl


def Pairs(folders) -> list[tuple[Path, Path]]:
    """(dae, stl) of each name that has one of each in the same folder
    tree (the nearest common parent), sorted."""
    found = collections.defaultdict(lambda: {".dae": [], ".stl": []})
    for folder in folders:
        for path in sorted(Path(folder).rglob("*")):
            ext = path.suffix.lower()
            if ext in (".dae", ".stl") and path.is_file():
                # Grouped by the folder above visual/ or collision/ (or
                # the file's own folder) and the name.
                parent = path.parent
                if parent.name.lower() in ("visual", "collision"):
                    parent = parent.parent
                found[(parent, path.stem.lower())][ext].append(path)
    return [
        (files[".dae"][0], files[".stl"][0])
        for _, files in sorted(found.items())
        if len(files[".dae"]) == 1 and len(files[".stl"]) == 1
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folders", nargs="+")
    args = parser.parse_args()
    pairs = Pairs(args.folders)
    if not pairs:
        parser.error(f"no .dae/.stl pairs under {args.folders}")
    print(
        "| visual (COLLADA) | triangles | collision (STL) | triangles | "
        "largest bounds difference, mm | read s |"
    )
    print("|---|---|---|---|---|---|")
    worst = []
    for dae, stl in pairs:
        start = time.perf_counter()
        visual = ReadCollada(dae)
        vertices, triangles = ReadStl(stl)
        seconds = time.perf_counter() - start
        bounds = np.concatenate(
            [visual.vertices.min(0), visual.vertices.max(0)]
        ) - np.concatenate([vertices.min(0), vertices.max(0)])
        worst.append(1000 * np.max(np.abs(bounds)))
        print(
            f"| {dae} | {len(visual.triangles)} | {stl} | {len(triangles)} | "
            f"{worst[-1]:.2f} | {seconds:.2f} |",
            flush=True,
        )
    print(
        f"\n{len(pairs)} pairs: largest bounds difference median "
        f"{np.median(worst):.2f} mm, largest {max(worst):.2f} mm; "
        f"{sum(w <= 0.5 for w in worst)} within 0.5 mm"
    )


if __name__ == "__main__":
    main()
