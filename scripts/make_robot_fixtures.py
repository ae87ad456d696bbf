"""Writes crates/praxis-env/tests/fixtures/robots/: three arms of three makers from the URDF
corpus (scripts/bench_urdf_corpus.sh's virtualenv) — Universal Robots' UR5
(example-robot-data), KUKA's LBR iiwa 14 (pybullet_data) and UFACTORY's xArm 6
(pybullet_data) — each URDF as published but with its visuals dropped and every collision
mesh replaced by the vertices and faces of its convex hull (what praxis and PyBullet collide
with), so the fixtures are small and give the same collision shapes.
Run: target/urdf-corpus-venv/bin/python scripts/make_robot_fixtures.py (needs scipy)."""

from __future__ import annotations

import re
import struct
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

SITE = Path(sys.prefix) / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
ERD = SITE / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
PB = SITE / "pybullet_data"
OUT = Path(__file__).resolve().parents[1] / "crates" / "praxis-env" / "tests" / "fixtures" / "robots"

ROBOTS = {
    "ur5": (ERD / "ur_description" / "urdf" / "ur5_robot.urdf", ERD.parent),
    "iiwa14": (PB / "kuka_iiwa" / "model.urdf", PB / "kuka_iiwa"),
    "xarm6": (PB / "xarm" / "xarm6_robot.urdf", PB / "xarm"),
}


def vertices(path: Path) -> np.ndarray:
    data = path.read_bytes()
    if path.suffix.lower() == ".obj":
        rows = [line.split()[1:4] for line in data.decode(errors="replace").splitlines() if line.startswith("v ")]
        return np.array(rows, dtype=float)
    if path.suffix.lower() == ".stl":
        if data[:5] == b"solid" and b"facet" in data[:400]:
            rows = re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data)
            return np.array(rows, dtype=float)
        n = struct.unpack("<I", data[80:84])[0]
        tri = np.frombuffer(data[84 : 84 + 50 * n], dtype=np.dtype([("n", "<3f4"), ("v", "<9f4"), ("a", "<u2")]))
        return tri["v"].reshape(-1, 3).astype(float)
    raise ValueError(f"{path}: not an OBJ or STL mesh")


def resolve(filename: str, urdf_dir: Path, package_root: Path) -> Path:
    if filename.startswith("package://"):
        rest = filename[len("package://") :]
        for cand in (package_root / rest, package_root / rest.split("/", 1)[1]):
            if cand.is_file():
                return cand
    cand = urdf_dir / filename
    if cand.is_file():
        return cand
    raise FileNotFoundError(filename)


def write_robot(name: str, urdf: Path, package_root: Path) -> None:
    out = OUT / name
    (out / "hulls").mkdir(parents=True, exist_ok=True)
    text = urdf.read_text()
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<visual\s.*?</visual>", "", text, flags=re.S)
    done: dict[str, str] = {}

    def hull(m: re.Match) -> str:
        filename = m.group(1)
        if filename not in done:
            v = vertices(resolve(filename, urdf.parent, package_root))
            h = ConvexHull(v)
            stem = Path(filename).stem
            lines = [f"# convex hull of {Path(filename).name} ({len(v)} vertices)"]
            index = {int(i): k + 1 for k, i in enumerate(h.vertices)}
            lines += [f"v {v[i][0]:.6f} {v[i][1]:.6f} {v[i][2]:.6f}" for i in h.vertices]
            lines += [f"f {index[a]} {index[b]} {index[c]}" for a, b, c in h.simplices]
            (out / "hulls" / f"{stem}.obj").write_text("\n".join(lines) + "\n")
            done[filename] = f"hulls/{stem}.obj"
        return f'filename="{done[filename]}"'

    text = re.sub(r'filename="([^"]+\.(?:stl|STL|obj))"', hull, text)
    (out / f"{name}.urdf").write_text(text)
    print(name, len(done), "hulls")


def main() -> None:
    for name, (urdf, package_root) in ROBOTS.items():
        write_robot(name, urdf, package_root)


if __name__ == "__main__":
    main()
