"""The URDF corpus: every .urdf of pybullet_data (but its 1000 generated random_urdfs) and
example-robot-data that PyBullet loads,
loaded by praxis (`praxis robot show`). Prints the figure and each refusal with its message;
writes the details as JSON. Run by scripts/bench_urdf_corpus.sh (which installs the peers)."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

PYBULLET_PROBE = """
import sys, pybullet as p, pybullet_data
p.connect(p.DIRECT)
p.setAdditionalSearchPath(pybullet_data.getDataPath())
for d in sys.argv[2:]:
    p.setAdditionalSearchPath(d)
body = p.loadURDF(sys.argv[1])
print("ok", p.getNumJoints(body))
"""


def corpus_files():
    import pybullet_data

    roots = [Path(pybullet_data.getDataPath())]
    erd = Path(sys.prefix) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
    if not erd.is_dir():
        import glob

        found = glob.glob(
            str(
                Path(sys.prefix)
                / "lib"
                / "python*"
                / "site-packages"
                / "cmeel.prefix"
                / "share"
                / "example-robot-data"
                / "robots"
            )
        )
        erd = Path(found[0]) if found else erd
    if erd.is_dir():
        roots.append(erd)
    # pybullet_data's random_urdfs/ are 1000 generated objects of one template: left out.
    files = sorted(str(f) for r in roots for f in r.rglob("*.urdf") if "random_urdfs" not in f.parts)
    return files, roots


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--praxis", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    files, roots = corpus_files()
    package_dirs = [str(r) for r in roots]
    rows = []
    for f in files:
        try:
            pb = subprocess.run(
                [sys.executable, "-c", PYBULLET_PROBE, f, *package_dirs],
                check=False,
                capture_output=True,
                text=True,
                timeout=120,
            )
            pybullet_ok = pb.returncode == 0 and "ok" in pb.stdout
        except subprocess.TimeoutExpired:
            pybullet_ok = False
        if not pybullet_ok:
            rows.append({"file": f, "pybullet": False})
            continue
        cmd = [args.praxis, "robot", "show", f]
        for d in package_dirs:
            cmd += ["--package-path", d]
        try:
            px = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=300)
            ok, err = px.returncode == 0, px.stderr
        except subprocess.TimeoutExpired:
            ok, err = False, "timed out after 300 s"
        warnings = [line for line in err.splitlines() if line.startswith("warning:")]
        errors = [line for line in err.splitlines() if not line.startswith("warning:") and line.strip()]
        rows.append(
            {
                "file": f,
                "pybullet": True,
                "praxis": ok,
                "warnings": len(warnings),
                "error": "" if ok else (errors[0] if errors else err.strip()[:300]),
            }
        )
    loadable = [r for r in rows if r["pybullet"]]
    loaded = [r for r in loadable if r["praxis"]]
    common = os.path.commonpath(files) if files else ""
    for r in loadable:
        if not r["praxis"]:
            print(f"refused: {os.path.relpath(r['file'], common)}: {r['error']}")
    share = 100.0 * len(loaded) / max(len(loadable), 1)
    print(
        f"URDF corpus: {len(files)} files, {len(loadable)} load in PyBullet; praxis loads "
        f"{len(loaded)} of them ({share:.1f} %), {sum(r['warnings'] for r in loaded)} warnings"
    )
    Path(args.out).write_text(
        json.dumps(
            {
                "files": len(files),
                "pybullet_loads": len(loadable),
                "praxis_loads": len(loaded),
                "share_percent": share,
                "rows": rows,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
