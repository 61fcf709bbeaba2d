"""Make the screenshots of docs/rerun.md: the shipped scenarios in Rerun's web viewer
(headless Chromium, software WebGL, everything on 127.0.0.1), untouched but for the time
cursor. Run from the repository: python docs/images/screenshots.py  (a few minutes)."""

import io
import sys
import tempfile
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from test_rerun_viewer import Viewer  # noqa: E402

from entrain.scenarios.load import load_scenario  # noqa: E402
from entrain.scenarios.run import run_scenario  # noqa: E402

SHOTS = [  # file, scenario, time cursor as a fraction of the run (None: where the viewer starts), theme, tab
    ("one_walker.png", "flat_walk", 0.75, False, None),
    ("side_by_side_before_coupling.png", "side_by_side", 7.0 / 40, False, None),
    ("side_by_side_locking.png", "side_by_side", 12.5 / 40, False, None),
    ("side_by_side_locked.png", "side_by_side", 30.0 / 40, False, None),
    ("side_by_side_locked_dark.png", "side_by_side", 30.0 / 40, True, None),
    ("side_by_side_walker_a.png", "side_by_side", 30.0 / 40, False, (138, 545)),
    ("chain_of_four.png", "chain_of_four", 70.0 / 80, False, None),
]


def small_png(png: bytes, path: Path, width: int = 1200) -> None:
    img = Image.open(io.BytesIO(png)).convert("RGB")
    img = img.resize((width, round(img.height * width / img.width)), Image.LANCZOS)
    img.save(path, optimize=True)  # no palette: a quantized one shifts the walkers' colours


def main(only=()):
    out = Path(__file__).resolve().parent
    with tempfile.TemporaryDirectory() as d:
        runs = {}
        for name in sorted({s[1] for s in SHOTS if not only or s[0] in only}):
            scn = load_scenario(ROOT / "scenarios" / "examples" / f"{name}.yaml")
            scn.output.figures = False
            run_scenario(scn, Path(d) / name, log=lambda m: None)
            runs[name] = Path(d) / name / f"{scn.name}.rrd"
        for file, name, at, dark, tab in SHOTS:
            if only and file not in only:
                continue
            viewer = Viewer(dark=dark)
            try:
                viewer.open(runs[name], settle=15.0)
                viewer.pause_at(at)
                if tab:
                    viewer.click(*tab)
                    import time

                    time.sleep(3)
                small_png(viewer.screenshot(), out / file)
            finally:
                viewer.close()
            print(file)


if __name__ == "__main__":
    main(sys.argv[1:])
