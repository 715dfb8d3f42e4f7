"""Regenerate the project's hand models in ``embodiments/`` (maintainers only; outputs are committed).

Robot hands: kinematics (link/joint names, origins, axes, limits) and link masses are read from the vendor
URDFs in the reference folder; collision/visual geometry is one primitive per link fitted by
:func:`maniptrans.embodiments.urdf_tools.fit_primitive`, inertias are recomputed from those primitives.
MANO: built from the public mean-shape skeleton numbers by :mod:`maniptrans.embodiments.mano_hand`.

Usage: ``python tools/build_hand_models.py --reference ../shared``
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from maniptrans.embodiments.mano_hand import build_mano_model
from maniptrans.embodiments.urdf_tools import mirror_model, primitive_model_from_urdf, write_urdf

ROOT = Path(__file__).resolve().parents[1]

VENDOR = {
    "inspire": {
        "right": "assets/hands/inspire/inspire_hand_right.urdf",
        "left": "assets/hands/inspire/inspire_hand_left.urdf",
        "source": "Unitree avp_teleoperate inspire_hand URDF (Apache-2.0), commit 728ffa0f",
    },
    "shadow": {
        "right": "assets/hands/shadow/dexurdf/shadow_hand_right_woarm.urdf",
        "left": "assets/hands/shadow/dexurdf/shadow_hand_left_woarm.urdf",
        "source": "dex-urdf shadow_hand, no-arm variant (Apache-2.0), commit 93505db3",
    },
    "allegro": {
        "right": "assets/hands/allegro/dexurdf/allegro_hand_right.urdf",
        "left": "assets/hands/allegro/dexurdf/allegro_hand_left.urdf",
        "source": "dex-urdf allegro_hand (BSD), commit 93505db3",
    },
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reference", default=str(ROOT.parent / "shared"), help="reference folder (assets/, data/)")
    ap.add_argument("--hands", nargs="*", default=["inspire", "shadow", "allegro", "mano"])
    args = ap.parse_args()
    ref = Path(args.reference)
    for hand in args.hands:
        out = ROOT / "embodiments" / hand
        out.mkdir(parents=True, exist_ok=True)
        if hand == "mano":
            data = json.loads((ref / "data/human/mano_reference/mano_reference_joints.json").read_text())
            right = build_mano_model(data["right"]["template_joints16_flat"], data["right"]["tips5_flat_artigrasp"])
            models = {"right": right, "left": mirror_model(right, axis="x")}
            src = "articulated MANO from the mean-shape template skeleton (betas = 0); left = mirror in x"
        else:
            models = {side: primitive_model_from_urdf(ref / VENDOR[hand][side]) for side in ("right", "left")}
            src = VENDOR[hand]["source"]
        for side, model in models.items():
            header = (
                f"maniptrans {hand} {side} hand: kinematics from {src}; primitive geometry, masses and "
                "inertias by maniptrans tools/build_hand_models.py"
            )
            write_urdf(model, out / f"{side}.urdf", header=header)
            print(
                f"wrote {out / f'{side}.urdf'}: {len(model.links)} links, "
                f"{sum(j.kind != 'fixed' for j in model.joints)} joints"
            )


if __name__ == "__main__":
    main()
