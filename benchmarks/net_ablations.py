"""What the choices the paper leaves open do to the replication: presentation order, how the
description's outputs are combined, and rehearsal of earlier levels.

    python benchmarks/net_ablations.py              # 30 seeds, 12 setups, about 15 s
    python benchmarks/net_ablations.py --seeds 100

Every setup trains the paper's lexicon with the paper's parameters (3 x 30,000 iterations,
learning rate 0.2, momentum 0.9) and changes one of ``presentation``, ``combine`` and
``rehearse``. Reported per setup: the median final RMSE of each stage, the fraction of seeds
with every stage below 0.02 at its end, the RMSE of BG after the whole curriculum (how much
the primitives were disturbed) and the fidelity of each level at the end.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

import kb
import net
from net.report import markdown


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=30)
    args = parser.parse_args()
    base = kb.load()
    rows = []
    for presentation, combine, rehearse in itertools.product(
        ("shuffled", "cyclic"), ("max", "mean", "sum-clipped"), (False, True)
    ):
        config = net.TrainingConfig(presentation=presentation, combine=combine, rehearse=rehearse)
        run = net.train(base, config, seeds=range(args.seeds))
        last = run.levels[-1]
        below = np.stack([level.final_rmse < 0.02 for level in run.levels]).all(axis=0)
        rows.append(
            [
                presentation,
                combine,
                "yes" if rehearse else "no",
                " / ".join(f"{np.median(level.final_rmse):.4f}" for level in run.levels),
                f"{100 * below.mean():.0f}%",
                f"{np.median(last.retention[:, 0]):.4f}",
                " / ".join(f"{value:.2f}" for value in last.fidelity.mean(axis=0)),
            ]
        )
    header = ["presentation", "combine", "rehearse", "median final RMSE BG / HG1 / HG2"]
    header += ["seeds all < 0.02", "BG RMSE at the end", "fidelity at the end BG / HG1 / HG2"]
    print(f"{args.seeds} seeds each\n")
    print(markdown(header, rows))


if __name__ == "__main__":
    main()
