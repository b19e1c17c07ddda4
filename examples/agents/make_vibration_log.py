"""Write ``vibration_log_synthetic.csv``: a SYNTHETIC camera log of a vibration-driven agent.

Not measured data. The thesis (7.7.1, figs. 7.44-7.45) shows a frequency sweep in which the
agent moves most at distinct frequencies, 3700 Hz being about as good for translation as for
rotation and 10300 Hz turning more than it translates; it gives no numbers to copy, so the
heights and widths below are invented to look like that. The agent moves at constant velocity
during each 1 s dwell of a 1.1-14.9 kHz sweep in 200 Hz steps, seen at 60 fps with independent
Gaussian tracking noise (2 um, 0.5 deg), seed 2026. Run from the repository root:

    python examples/agents/make_vibration_log.py

and analyse it with ``premo agent tracking examples/agents/vibration_log_synthetic.csv``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from premo.microagent.vibration_log import synthetic_log, write_tracking_csv

SEED = 2026
FREQUENCIES = np.arange(1100.0, 15000.0, 200.0)


def resonance(f: np.ndarray, centre: float, width: float, height: float) -> np.ndarray:
    """A Lorentzian bump: the shape of a damped resonance's power near its peak."""
    return height / (1.0 + ((f - centre) / width) ** 2)


def main() -> None:
    f = FREQUENCIES
    speed = resonance(f, 3700, 300, 200e-6) + resonance(f, 10300, 400, 40e-6) + 5e-6
    omega = resonance(f, 3700, 300, np.radians(20)) + resonance(f, 10300, 400, np.radians(60))
    heading = np.radians(20.0)
    log = synthetic_log(
        f,
        speed * np.cos(heading),
        speed * np.sin(heading),
        omega,
        dwell=1.0,
        fps=60.0,
        position_noise=2e-6,
        angle_noise=np.radians(0.5),
        seed=SEED,
    )
    out = Path(__file__).with_name("vibration_log_synthetic.csv")
    write_tracking_csv(
        out,
        log,
        (
            "SYNTHETIC DATA, not a measurement: written by examples/agents/make_vibration_log.py",
            f"(seed {SEED}); peaks put at 3700 Hz and 10300 Hz after thesis figs. 7.44-7.45",
        ),
    )
    print(f"wrote {out} ({log.time.size} frames)")


if __name__ == "__main__":
    main()
