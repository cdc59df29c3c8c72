"""Sec. 4.2: render and localise 10^5 tactile frames in one vectorised call each."""

import numpy as np
from run import best_of, report

from tactstiff import tactile


def main() -> None:
    n = 100_000
    arc, axial, force = tactile.random_contacts(n, rng=0)
    tactile.render_frame(arc[:10], axial[:10], force[:10], rng=0)  # lambdify + sensor, untimed
    gen = np.random.default_rng(1)
    frames = tactile.render_frame(arc, axial, force, rng=gen)
    t_ideal = best_of(lambda: tactile.render_frame(arc, axial, force, noise=False), repeat=3)
    t_noisy = best_of(lambda: tactile.render_frame(arc, axial, force, rng=gen), repeat=3)
    t_loc = best_of(lambda: tactile.locate_thresholded_centroid(frames), repeat=3)
    report("render_frame, 10^5 ideal frames", t_ideal * 1e3, "ms")
    report("render_frame, 10^5 frames with read-out chain", t_noisy * 1e3, "ms")
    report("locate_thresholded_centroid, 10^5 frames", t_loc * 1e3, "ms")
    report("render + localise 10^5 frames", (t_noisy + t_loc) * 1e3, "ms", "(target < 1000 ms)")
    for scheme in ("centroid", "peak", "fit"):
        t = best_of(lambda s=scheme: tactile.locate(frames, s), repeat=3)
        report(f"locate_{scheme}, 10^5 frames", t * 1e3, "ms")
    t = best_of(lambda: tactile.orientation_error_from_touch(n=4000), repeat=3)
    report("orientation_error_from_touch, 4000 grasps", t * 1e3, "ms")
