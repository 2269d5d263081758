"""Time to turn a Robot into a compiled MuJoCo model, for small, medium and large robots.

Run: ``.venv/bin/python benchmarks/bench_mjcf.py``. Prints median milliseconds per stage:
``to_spec`` (includes one compile for the start-pose placement), ``to_xml``,
``spec.compile``, the self-collision check, and ``compile_model`` end to end (validation +
emission + compile), each on flat ground and on the 42-box stepped terrain. Then the export
(``to_xml_string`` on flat ground) of walker-shaped designs of 1k, 10k and 100k links, with
the process's peak memory; ``--large-only`` prints only that table.
"""

from __future__ import annotations

import resource
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "mjcf"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "derive"))

import robots

from rgdsl.mjcf import check_self_collision, compile_model, to_spec
from rgdsl.terrain import load_terrain


def median_ms(fn: Callable[[], object], repeat: int = 25) -> float:
    fn()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000.0 * statistics.median(times)


def large_rows() -> None:
    """Seconds and peak memory of exporting large designs (each once)."""
    from derive_fixtures import large_design

    from rgdsl.diag import MjcfCompileError
    from rgdsl.mjcf.emit import to_xml_string
    from rgdsl.robot import build_robot

    flat = load_terrain("flat")
    print(f"{'links':>7} {'bodies':>7} {'export s':>9} {'MB xml':>7} {'peak MB':>8}")
    for links in (1_000, 10_000, 100_000):
        robot = build_robot(large_design(links // 5, fanout=3))
        start = time.perf_counter()
        try:
            xml = to_xml_string(robot, flat)
        except MjcfCompileError as err:
            print(f"{len(robot.links):>7}  refused: {str(err)[:70]}...")
            continue
        elapsed = time.perf_counter() - start
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(
            f"{len(robot.links):>7} {xml.count('<body '):>7} {elapsed:>9.2f} "
            f"{len(xml) / 1e6:>7.1f} {peak:>8.0f}"
        )
    print("(seconds on one core; peak = the process's largest resident size so far)")


def main() -> None:
    if "--large-only" in sys.argv:
        large_rows()
        return
    sizes = {
        "small (1 seg, 2 legs x 1)": robots.chain(1, 1, 1),
        "medium (2 seg, 4 legs x 2)": robots.quadruped(),
        "large (6 seg, 12 legs x 3)": robots.chain(6, 1, 3),
    }
    flat, stepped = load_terrain("flat"), load_terrain("stepped")
    header = (
        f"{'robot':<28}{'links':>6}{'dof':>5}{'to_spec':>9}{'to_xml':>8}{'compile':>9}"
        f"{'selfcol':>9}{'model/flat':>12}{'model/stepped':>15}"
    )
    print(header)
    print("-" * len(header))
    for name, robot in sizes.items():
        spec = to_spec(robot, flat)
        row = (
            median_ms(lambda r=robot: to_spec(r, flat)),
            median_ms(spec.to_xml),
            median_ms(spec.compile),
            median_ms(lambda r=robot: check_self_collision(r)),
            median_ms(lambda r=robot: compile_model(r, flat)),
            median_ms(lambda r=robot: compile_model(r, stepped)),
        )
        print(
            f"{name:<28}{len(robot.links):>6}{robot.dof:>5}{row[0]:>9.2f}{row[1]:>8.2f}"
            f"{row[2]:>9.2f}{row[3]:>9.2f}{row[4]:>12.2f}{row[5]:>15.2f}"
        )
    print("(median milliseconds per call)")
    print()
    large_rows()


if __name__ == "__main__":
    main()
