"""Plans a painting from a sound and paints it on the twin, with the sfrida
Python module: the planned picture, the twin's canvas and the run folder.

    PYTHONPATH=build/python /usr/bin/python3 examples/paint_from_sound.py assets/sounds/thunder.wav runs/py_thunder

Writes DIR/planned.png, DIR/plan.json and the run folder DIR/run (canvas.png,
report.json, video.mp4, ... as `sfrida execute` writes them).
"""
import pathlib
import sys

import numpy as np
import sfrida


def main():
    sound, out = sys.argv[1], pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    result = sfrida.plan(audio=sound, strokes=60, iters=60, width=128, seed=1,
                         progress=lambda done, total, loss: print(f"\rplan {done}/{total} loss {loss:.4f}", end=""))
    print()
    result["plan"].save(str(out / "plan.json"))
    sfrida.write_png(str(out / "planned.png"), result["planned"])
    print(f"painting {len(result['plan'])} strokes on the twin (a few minutes)...")
    canvas, report = sfrida.Twin(robot="xarm7").execute(str(out / "plan.json"), out=str(out / "run"), video=True)
    print(f"painted: {len(report['strokes'])} strokes, {report['sim_time_s']:.0f} s of sim time; "
          f"mean canvas brightness {float(np.mean(canvas)):.3f}; {out / 'run'}")


if __name__ == "__main__":
    main()
